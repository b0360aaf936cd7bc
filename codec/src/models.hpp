#pragma once
// Adaptive models over the binary range coder: an Elias-gamma-like integer model (magnitude
// class, then sign, then mantissa bits, the leading mantissa bits modelled per class). Encoder
// and decoder use the same model objects, so their adaptation stays in lock step.

#include <array>
#include <bit>
#include <cstdint>
#include <cstdlib>

#include "range_coder.hpp"

namespace pmc::codec {

// Unsigned integers up to 2^32 - 1. Class k = bit width (0 for value 0), coded in unary ("is
// the class above i?" for i = 0, 1, ... with one model each); the k-1 bits below the leading
// one follow, the top k_modelled of them adaptive, the rest raw. Unary rather than a 6-level
// bit tree: residual classes are small, so most values take fewer decisions, and each decision
// has a model of its own that learns quickly (measured on the corpus: mean 17.29 -> 17.16 bpv
// at 10 bits).
//
// The encode functions take any coder with encode_bit(BitModel&, int) and
// encode_raw_bits(value, count): the range encoder, or the encoder's decision log.
class UnsignedModel {
  public:
    static constexpr int k_classes = 33;
    static constexpr int k_modelled = 2;

    template <typename Encoder>
    void encode(Encoder& enc, std::uint32_t value) {
        const int k = std::bit_width(value);
        for (int i = 0; i < k_classes - 1; ++i) {
            enc.encode_bit(m_class[i], i < k ? 1 : 0);
            if (i >= k)
                break;
        }
        if (k <= 1)
            return;
        encode_mantissa(enc, value, k);
    }
    // Every unary code names a class, so this cannot fail; callers still check, as they do
    // for every model (the decoder's overrun check is what catches a corrupt chunk).
    bool decode(RangeDecoder& dec, std::uint32_t& value) {
        std::uint32_t k = 0;
        while (k < k_classes - 1 && dec.decode_bit(m_class[k]))
            ++k;
        if (k <= 1) {
            value = k;
            return true;
        }
        value = decode_mantissa(dec, static_cast<int>(k));
        return true;
    }

  private:
    template <typename Encoder>
    void encode_mantissa(Encoder& enc, std::uint32_t value, int k) {
        int remaining = k - 1;
        std::uint32_t node = 1;
        for (int i = 0; i < k_modelled && remaining > 0; ++i) {
            --remaining;
            const int bit = (value >> remaining) & 1;
            enc.encode_bit(m_mantissa[k][node], bit);
            node = (node << 1) | bit;
        }
        if (remaining > 0)
            enc.encode_raw_bits(value & ((1u << remaining) - 1), remaining);
    }
    std::uint32_t decode_mantissa(RangeDecoder& dec, int k) {
        int remaining = k - 1;
        std::uint32_t value = 1;
        std::uint32_t node = 1;
        for (int i = 0; i < k_modelled && remaining > 0; ++i) {
            --remaining;
            const int bit = dec.decode_bit(m_mantissa[k][node]);
            node = (node << 1) | bit;
            value = (value << 1) | static_cast<std::uint32_t>(bit);
        }
        if (remaining > 0)
            value = (value << remaining) | dec.decode_raw_bits(remaining);
        return value;
    }

    std::array<BitModel, k_classes - 1> m_class{};  // unary: "class > i"
    std::array<std::array<BitModel, 1u << k_modelled>, k_classes> m_mantissa{};
};

// Signed integers with |value| < 2^31: magnitude with UnsignedModel, then an adaptive sign.
class SignedModel {
  public:
    template <typename Encoder>
    void encode(Encoder& enc, std::int32_t value) {
        const std::uint32_t magnitude = static_cast<std::uint32_t>(std::abs(value));
        m_magnitude.encode(enc, magnitude);
        if (magnitude != 0)
            enc.encode_bit(m_sign, value < 0 ? 1 : 0);
    }
    bool decode(RangeDecoder& dec, std::int32_t& value) {
        std::uint32_t magnitude;
        if (!m_magnitude.decode(dec, magnitude) || magnitude > 0x7FFFFFFFu)
            return false;
        value = static_cast<std::int32_t>(magnitude);
        if (magnitude != 0 && dec.decode_bit(m_sign))
            value = -value;
        return true;
    }

  private:
    UnsignedModel m_magnitude;
    BitModel m_sign;
};

}  // namespace pmc::codec

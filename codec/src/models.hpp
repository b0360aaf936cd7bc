#pragma once
// Adaptive models over the binary range coder: bit trees for small alphabets and an
// Elias-gamma-like integer model (magnitude class, then sign, then mantissa bits, the leading
// mantissa bits modelled per class). Encoder and decoder use the same model objects, so their
// adaptation stays in lock step. All models start from the same state in every chunk.

#include <array>
#include <bit>
#include <cstdint>
#include <cstdlib>

#include "range_coder.hpp"

namespace pmc::codec {

// Codes values 0 .. 2^Bits - 1, most significant bit first, each bit in the context of the
// bits above it.
template <int Bits>
struct BitTreeModel {
    std::array<BitModel, (1u << Bits)> nodes{};

    void encode(RangeEncoder& enc, std::uint32_t value) {
        std::uint32_t node = 1;
        for (int i = Bits - 1; i >= 0; --i) {
            const int bit = (value >> i) & 1;
            enc.encode_bit(nodes[node], bit);
            node = (node << 1) | bit;
        }
    }
    std::uint32_t decode(RangeDecoder& dec) {
        std::uint32_t node = 1;
        for (int i = 0; i < Bits; ++i)
            node = (node << 1) | dec.decode_bit(nodes[node]);
        return node - (1u << Bits);
    }
};

// Unsigned integers up to 2^32 - 1. Class k = bit width (0 for value 0); the k-1 bits below
// the leading one follow, the top k_modelled of them adaptive, the rest raw.
class UnsignedModel {
  public:
    static constexpr int k_classes = 33;
    static constexpr int k_modelled = 2;

    void encode(RangeEncoder& enc, std::uint32_t value) {
        const int k = std::bit_width(value);
        m_class.encode(enc, static_cast<std::uint32_t>(k));
        if (k <= 1)
            return;
        encode_mantissa(enc, value, k);
    }
    // Returns false for a class that cannot occur (a corrupt stream).
    bool decode(RangeDecoder& dec, std::uint32_t& value) {
        const std::uint32_t k = m_class.decode(dec);
        if (k >= k_classes)
            return false;
        if (k <= 1) {
            value = k;
            return true;
        }
        value = decode_mantissa(dec, static_cast<int>(k));
        return true;
    }

  private:
    void encode_mantissa(RangeEncoder& enc, std::uint32_t value, int k) {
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

    BitTreeModel<6> m_class;  // 64 leaves; classes above 32 are corrupt
    std::array<std::array<BitModel, 1u << k_modelled>, k_classes> m_mantissa{};
};

// Signed integers with |value| < 2^31: magnitude with UnsignedModel, then an adaptive sign.
class SignedModel {
  public:
    void encode(RangeEncoder& enc, std::int32_t value) {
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

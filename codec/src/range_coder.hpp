#pragma once
// Binary adaptive range coder (the carry-propagating 32-bit design popularised by LZMA): every
// symbol pmc codes is decomposed into adaptive binary decisions or raw bits. Each LOD chunk is
// one complete coder session: RangeEncoder::finish() flushes it, so chunks decode on their own.
//
// Hostile input: RangeDecoder never reads past its span; past the end it feeds zero bytes and
// records the overrun (overran()), which the caller treats as corruption. Decoding always
// terminates because callers bound the number of symbols they read.

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace pmc::codec {

inline constexpr int k_probability_bits = 12;
inline constexpr std::uint16_t k_probability_one = 1u << k_probability_bits;

namespace detail {
// min(bit width of seen + 1, floor) for seen = 0..63 (BitModel::adapt).
constexpr std::array<std::uint8_t, 64> adaptation_shifts(int floor) {
    std::array<std::uint8_t, 64> t{};
    for (unsigned s = 0; s < 64; ++s) {
        const int width = std::bit_width(s + 1u);
        t[s] = static_cast<std::uint8_t>(width < floor ? width : floor);
    }
    return t;
}
}  // namespace detail

// Probability that the next bit is 0, as the mean of two adaptive estimates: a fast one that
// follows local changes and a slow one that settles on the long-run rate. Both learn fast at
// first: the step size starts at 1/2 and shrinks with the symbols seen (shift = bit width of
// seen + 1) until it reaches each estimate's own floor, 1/16 and 1/128. The estimates are kept
// in 1/65536 so the slow one can still move near 0 and 1; the coder reads the mean in 1/4096.
//
// Measured on the 41 manifold corpus meshes, against one estimate whose step floor is 1/32:
// mean 17.42 -> 17.29 bpv at 10 bits and 22.61 -> 22.48 at 12; median pmc/Draco on triangle
// meshes 1.118 -> 1.107 at 10 bits. Floors 1/32 + 1/128 and 1/16 + 1/64 or 1/256 gave the same
// within 0.3%; 1/8 + 1/64 was worse on triangle meshes.
struct BitModel {
    static constexpr int k_fast_shift = 4;
    static constexpr int k_slow_shift = 7;
    // seen stops here: bit width 7 = both floors reached.
    static constexpr std::uint16_t k_last_seen = (1u << (k_slow_shift - 1)) - 1;
    static constexpr std::array<std::uint8_t, 64> k_fast_shifts =
        detail::adaptation_shifts(k_fast_shift);
    static constexpr std::array<std::uint8_t, 64> k_slow_shifts =
        detail::adaptation_shifts(k_slow_shift);
    static_assert(k_last_seen == 63);
    static constexpr std::uint32_t k_one = 1u << 16;

    std::uint16_t fast = k_one / 2;
    std::uint16_t slow = k_one / 2;
    std::uint16_t seen = 0;  // symbols seen, saturating once both step sizes are final

    // In 1/4096, within [1, 4095] so that both symbols stay codable: fast + slow lies in
    // [2, 131070], so only the lower bound can be reached.
    std::uint32_t p0() const {
        const std::uint32_t p =
            (static_cast<std::uint32_t>(fast) + slow) >> (17 - k_probability_bits);
        return p < 1 ? 1 : p;
    }

    // The adaptation both coders apply after a bit, so encoder and decoder stay in step. The
    // estimates stay within [1, 65535]: a step never reaches the bound it moves towards.
    // Each shift is min(bit width of seen + 1, floor); seen stops at 63, where both floors
    // are reached, so the shifts come from tables of 64.
    void adapt(int bit) {
        const int fast_shift = k_fast_shifts[seen];
        const int slow_shift = k_slow_shifts[seen];
        seen = static_cast<std::uint16_t>(seen + (seen < k_last_seen ? 1 : 0));
        if (bit == 0) {
            fast = static_cast<std::uint16_t>(fast + ((k_one - fast) >> fast_shift));
            slow = static_cast<std::uint16_t>(slow + ((k_one - slow) >> slow_shift));
        } else {
            fast = static_cast<std::uint16_t>(fast - (fast >> fast_shift));
            slow = static_cast<std::uint16_t>(slow - (slow >> slow_shift));
        }
    }
};

// -log2(p / 4096) for p = 0..4096: the encoder's statistics and lane measurement, never the
// stream. Filled during static initialization (range_coder.cpp); nothing codes before main.
extern const std::array<float, k_probability_one + 1> k_bit_cost;

inline float bit_cost(const BitModel& model, int bit) {
    return k_bit_cost[bit == 0 ? model.p0() : k_probability_one - model.p0()];
}

inline constexpr std::uint32_t k_range_top = 1u << 24;

// encode_bit and decode_bit are defined here so the loops that code millions of decisions
// (DecisionLog::code, the decoder's chunk pass) inline them.
class RangeEncoder {
  public:
    void encode_bit(BitModel& model, int bit) {
        const std::uint32_t bound = (m_range >> k_probability_bits) * model.p0();
        if (bit == 0) {
            m_range = bound;
        } else {
            m_low += bound;
            m_range -= bound;
        }
        model.adapt(bit);
        while (m_range < k_range_top) {
            m_range <<= 8;
            shift_low();
        }
    }
    void encode_raw_bits(std::uint32_t value, int count);  // equiprobable, msb first
    std::vector<std::uint8_t> finish();                    // flush; the encoder is spent

  private:
    void shift_low();
    std::vector<std::uint8_t> m_out;
    std::uint64_t m_low = 0;
    std::uint32_t m_range = 0xFFFFFFFFu;
    std::uint8_t m_cache = 0;
    std::uint64_t m_pending = 1;  // bytes held back for carry propagation (cache included)
};

// Information content in bits (-log2 p) of `bit` in `model`, then the model adapts as a coder's
// would: what coding the bit would cost, without coding it (encoder decisions only).
inline float measure_bit(BitModel& model, int bit) {
    const float cost = bit_cost(model, bit);
    model.adapt(bit);
    return cost;
}

class RangeDecoder {
  public:
    explicit RangeDecoder(std::span<const std::uint8_t> bytes);
    int decode_bit(BitModel& model) {
        const std::uint32_t bound = (m_range >> k_probability_bits) * model.p0();
        int bit;
        if (m_code < bound) {
            m_range = bound;
            bit = 0;
        } else {
            m_code -= bound;
            m_range -= bound;
            bit = 1;
        }
        model.adapt(bit);
        while (m_range < k_range_top) {
            m_range <<= 8;
            m_code = (m_code << 8) | next_byte();
        }
        return bit;
    }
    std::uint32_t decode_raw_bits(int count);
    // True once the decoder needed bytes beyond its span (a corrupt or cut chunk).
    bool overran() const { return m_overrun > 4; }

  private:
    std::uint8_t next_byte() {
        if (m_pos < m_bytes.size())
            return m_bytes[m_pos++];
        ++m_overrun;
        return 0;
    }
    std::span<const std::uint8_t> m_bytes;
    std::size_t m_pos = 0;
    std::uint32_t m_code = 0;
    std::uint32_t m_range = 0xFFFFFFFFu;
    std::uint32_t m_overrun = 0;
};

}  // namespace pmc::codec

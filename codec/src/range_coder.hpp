#pragma once
// Binary adaptive range coder (the carry-propagating 32-bit design popularised by LZMA): every
// symbol pmc codes is decomposed into adaptive binary decisions or raw bits. Each LOD chunk is
// one complete coder session: RangeEncoder::finish() flushes it, so chunks decode on their own.
//
// Hostile input: RangeDecoder never reads past its span; past the end it feeds zero bytes and
// records the overrun (overran()), which the caller treats as corruption. Decoding always
// terminates because callers bound the number of symbols they read.

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

namespace pmc::codec {

inline constexpr int k_probability_bits = 12;
inline constexpr std::uint16_t k_probability_one = 1u << k_probability_bits;
inline constexpr int k_adaptation_shift = 5;

// Probability (in 1/4096) that the next bit is 0; adapts towards the bits it sees.
//
// Every chunk starts its models afresh, so how fast a model learns matters as much as where it
// settles: the step size starts at 1/2 and shrinks with the symbols seen (shift = bit width of
// seen + 1: 1, 2, 2, 3, 3, 3, 3, 4 x 8, then 5), which roughly follows a count-based estimate
// at first and ends as an exponential window of 32 symbols. Measured on the corpus against
// a fixed shift of 4: mean 23.41 -> 22.92 bpv at 12 bits; median pmc/Draco on triangle meshes
// 1.139 -> 1.122 at 10 bits and 1.053 -> 1.040 at 12.
struct BitModel {
    std::uint16_t p0 = k_probability_one / 2;
    std::uint16_t seen = 0;  // symbols seen, saturating once the step size is final

    // The adaptation both coders apply after a bit, so encoder and decoder stay in step.
    void adapt(int bit) {
        const int width = std::bit_width(static_cast<unsigned>(seen) + 1u);
        const int shift = width < k_adaptation_shift ? width : k_adaptation_shift;
        if (width < k_adaptation_shift)
            ++seen;
        if (bit == 0)
            p0 += (k_probability_one - p0) >> shift;
        else
            p0 -= p0 >> shift;
    }
};

class RangeEncoder {
  public:
    void encode_bit(BitModel& model, int bit);
    void encode_raw_bits(std::uint32_t value, int count);  // equiprobable, msb first
    std::vector<std::uint8_t> finish();                    // flush; the encoder is spent

    // Information content of everything coded so far, in bits (sum of -log2 p). Used for
    // the connectivity / geometry split in statistics; never affects the stream.
    double cost_bits() const { return m_cost; }

  private:
    void shift_low();
    std::vector<std::uint8_t> m_out;
    std::uint64_t m_low = 0;
    std::uint32_t m_range = 0xFFFFFFFFu;
    std::uint8_t m_cache = 0;
    std::uint64_t m_pending = 1;  // bytes held back for carry propagation (cache included)
    double m_cost = 0;
};

class RangeDecoder {
  public:
    explicit RangeDecoder(std::span<const std::uint8_t> bytes);
    int decode_bit(BitModel& model);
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

#include "range_coder.hpp"

#include <array>
#include <cmath>

namespace pmc::codec {

const std::array<float, k_probability_one + 1> k_bit_cost = [] {
    std::array<float, k_probability_one + 1> t{};
    t[0] = 32;
    for (std::uint32_t p = 1; p <= k_probability_one; ++p)
        t[p] = static_cast<float>(-std::log2(static_cast<double>(p) / k_probability_one));
    return t;
}();

void RangeEncoder::shift_low() {
    // A byte can be emitted once no carry can reach it: either the top byte of m_low is not
    // 0xFF, or a carry has just happened (bit 32 set).
    if (static_cast<std::uint32_t>(m_low) < 0xFF000000u || (m_low >> 32) != 0) {
        const auto carry = static_cast<std::uint8_t>(m_low >> 32);
        std::uint8_t byte = m_cache;
        do {
            m_out.push_back(static_cast<std::uint8_t>(byte + carry));
            byte = 0xFF;
        } while (--m_pending != 0);
        m_cache = static_cast<std::uint8_t>(m_low >> 24);
    }
    ++m_pending;
    m_low = (m_low & 0x00FFFFFFu) << 8;
}

void RangeEncoder::encode_raw_bits(std::uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) {
        m_range >>= 1;
        if ((value >> i) & 1u)
            m_low += m_range;
        while (m_range < k_range_top) {
            m_range <<= 8;
            shift_low();
        }
    }
}

std::vector<std::uint8_t> RangeEncoder::finish() {
    // Any value in [low, low + range) ends the session. range >= 2^24 after normalization, so
    // the interval holds a multiple of 2^24: its last three bytes are zero, and zero is what
    // the decoder reads past the end of a chunk, so they need not be written. Saves three
    // bytes per chunk (the decoder then reads three bytes past the end, within the four its
    // overrun check allows).
    m_low = (m_low + 0xFFFFFFu) & ~std::uint64_t{0xFFFFFFu};
    for (int i = 0; i < 5; ++i)
        shift_low();
    m_out.resize(m_out.size() - 3);
    // The first byte out is always the initial zero cache; the decoder skips it implicitly
    // by reading five bytes into a 32-bit code, so drop it to save a byte.
    if (!m_out.empty())
        m_out.erase(m_out.begin());
    return std::move(m_out);
}

RangeDecoder::RangeDecoder(std::span<const std::uint8_t> bytes) : m_bytes(bytes) {
    for (int i = 0; i < 4; ++i)
        m_code = (m_code << 8) | next_byte();
}

std::uint32_t RangeDecoder::decode_raw_bits(int count) {
    std::uint32_t value = 0;
    for (int i = 0; i < count; ++i) {
        m_range >>= 1;
        std::uint32_t bit = 0;
        if (m_code >= m_range) {
            m_code -= m_range;
            bit = 1;
        }
        value = (value << 1) | bit;
        while (m_range < k_range_top) {
            m_range <<= 8;
            m_code = (m_code << 8) | next_byte();
        }
    }
    return value;
}

}  // namespace pmc::codec

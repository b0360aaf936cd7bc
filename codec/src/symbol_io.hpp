#pragma once
// One code path for both directions: the chunk coders are templates over a writer (the
// encoder: values in, bits out; SymbolWriter codes at once, LogWriter logs for later) and
// SymbolReader (the decoder: bits in, values out). Writing each conquest once is what keeps
// the encoder and decoder from drifting apart.

#include <cstdint>

#include "decision_log.hpp"
#include "models.hpp"
#include "range_coder.hpp"

namespace pmc::codec {

class SymbolWriter {
  public:
    static constexpr bool k_decoding = false;
    bool bit(BitModel& m, int& value) {
        m_enc.encode_bit(m, value);
        return true;
    }
    bool uint(UnsignedModel& m, std::uint32_t& value) {
        m.encode(m_enc, value);
        return true;
    }
    bool raw_bit(int& value) {
        m_enc.encode_raw_bits(static_cast<std::uint32_t>(value), 1);
        return true;
    }
    bool raw_bits(int count, std::uint32_t& value) {  // count <= 32
        m_enc.encode_raw_bits(value, count);
        return true;
    }
    bool sint(SignedModel& m, std::int32_t& value) {
        m.encode(m_enc, value);
        return true;
    }
    RangeEncoder& encoder() { return m_enc; }

  private:
    RangeEncoder m_enc;
};

// The encoder's chunk pass: decisions go to a DecisionLog, to be range-coded once the
// chunk's starting model state is known (decision_log.hpp). lane_bit() logs a connectivity
// symbol in its models for both lanes.
class LogWriter {
  public:
    static constexpr bool k_decoding = false;
    explicit LogWriter(DecisionLog& log) : m_log(log) {}
    bool bit(BitModel& m, int& value) {
        m_log.encode_bit(m, value);
        return true;
    }
    bool lane_bit(BitModel& plain, BitModel& predicted, int& value) {
        m_log.encode_lane_bit(plain, predicted, value);
        return true;
    }
    bool sint(SignedModel& m, std::int32_t& value) {
        m_log.encode_signed(m, value);
        return true;
    }

  private:
    DecisionLog& m_log;
};

class SymbolReader {
  public:
    static constexpr bool k_decoding = true;
    explicit SymbolReader(std::span<const std::uint8_t> bytes) : m_dec(bytes) {}
    bool bit(BitModel& m, int& value) {
        value = m_dec.decode_bit(m);
        return !m_dec.overran();
    }
    bool uint(UnsignedModel& m, std::uint32_t& value) {
        return m.decode(m_dec, value) && !m_dec.overran();
    }
    bool raw_bit(int& value) {
        value = static_cast<int>(m_dec.decode_raw_bits(1));
        return !m_dec.overran();
    }
    bool raw_bits(int count, std::uint32_t& value) {
        value = m_dec.decode_raw_bits(count);
        return !m_dec.overran();
    }
    bool sint(SignedModel& m, std::int32_t& value) {
        return m.decode(m_dec, value) && !m_dec.overran();
    }
    bool overran() const { return m_dec.overran(); }

  private:
    RangeDecoder m_dec;
};

}  // namespace pmc::codec

#pragma once
// Little-endian byte writing and bounds-checked reading. ByteReader never reads past its end:
// every read reports failure instead, so hostile streams cannot cause out-of-bounds access.

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace pmc::codec {

class ByteWriter {
  public:
    void u8(std::uint8_t v) { m_bytes.push_back(v); }
    void u16(std::uint16_t v) { put_le(v, 2); }
    void u32(std::uint32_t v) { put_le(v, 4); }
    void u64(std::uint64_t v) { put_le(v, 8); }
    void f64(double v) {
        std::uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        u64(bits);
    }
    // LEB128: 7 bits per byte, high bit set on all but the last byte.
    void varint(std::uint64_t v) {
        while (v >= 0x80) {
            m_bytes.push_back(static_cast<std::uint8_t>(v | 0x80));
            v >>= 7;
        }
        m_bytes.push_back(static_cast<std::uint8_t>(v));
    }
    // A length-prefixed byte string (varint length, then the bytes).
    void text(std::string_view t) {
        varint(t.size());
        m_bytes.insert(m_bytes.end(), t.begin(), t.end());
    }
    void bytes(std::span<const std::uint8_t> b) {
        m_bytes.insert(m_bytes.end(), b.begin(), b.end());
    }

    std::vector<std::uint8_t>& data() { return m_bytes; }
    std::size_t size() const { return m_bytes.size(); }

  private:
    void put_le(std::uint64_t v, int n) {
        for (int i = 0; i < n; ++i)
            m_bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    }
    std::vector<std::uint8_t> m_bytes;
};

class ByteReader {
  public:
    explicit ByteReader(std::span<const std::uint8_t> bytes) : m_bytes(bytes) {}

    bool u8(std::uint8_t& v) { return get_le(v, 1); }
    bool u16(std::uint16_t& v) { return get_le(v, 2); }
    bool u32(std::uint32_t& v) { return get_le(v, 4); }
    bool u64(std::uint64_t& v) { return get_le(v, 8); }
    bool f64(double& v) {
        std::uint64_t bits;
        if (!u64(bits))
            return false;
        std::memcpy(&v, &bits, sizeof v);
        return true;
    }
    // Rejects encodings longer than 10 bytes or that overflow 64 bits.
    bool varint(std::uint64_t& v) {
        v = 0;
        for (int shift = 0; shift < 64; shift += 7) {
            if (m_pos >= m_bytes.size())
                return false;
            std::uint8_t b = m_bytes[m_pos++];
            if (shift == 63 && (b & 0x7e) != 0)
                return false;
            v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
            if ((b & 0x80) == 0)
                return true;
        }
        return false;
    }

    // A length-prefixed byte string (ByteWriter::text); false when it runs past the bytes or is
    // longer than max_length.
    bool text(std::string& t, std::size_t max_length) {
        std::uint64_t length;
        if (!varint(length) || length > remaining() || length > max_length)
            return false;
        t.assign(reinterpret_cast<const char*>(m_bytes.data() + m_pos),
                 static_cast<std::size_t>(length));
        m_pos += static_cast<std::size_t>(length);
        return true;
    }

    // Passes over n bytes; false (and nothing passed) when fewer remain.
    bool skip(std::size_t n) {
        if (remaining() < n)
            return false;
        m_pos += n;
        return true;
    }

    std::size_t position() const { return m_pos; }
    std::size_t remaining() const { return m_bytes.size() - m_pos; }

  private:
    template <typename T>
    bool get_le(T& v, int n) {
        if (remaining() < static_cast<std::size_t>(n))
            return false;
        std::uint64_t acc = 0;
        for (int i = 0; i < n; ++i)
            acc |= static_cast<std::uint64_t>(m_bytes[m_pos + i]) << (8 * i);
        m_pos += n;
        v = static_cast<T>(acc);
        return true;
    }
    std::span<const std::uint8_t> m_bytes;
    std::size_t m_pos = 0;
};

}  // namespace pmc::codec

#include "checksum.hpp"

#include <array>

namespace pmc::codec {
namespace {

// Slicing-by-4 tables, built at compile time.
constexpr std::array<std::array<std::uint32_t, 256>, 4> make_tables() {
    std::array<std::array<std::uint32_t, 256>, 4> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k)
            c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        t[0][i] = c;
    }
    for (std::uint32_t i = 0; i < 256; ++i) {
        for (int s = 1; s < 4; ++s)
            t[s][i] = (t[s - 1][i] >> 8) ^ t[0][t[s - 1][i] & 0xff];
    }
    return t;
}
constexpr auto k_tables = make_tables();

}  // namespace

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
    std::uint32_t c = 0xFFFFFFFFu;
    std::size_t i = 0;
    const std::size_t n = bytes.size();
    for (; i + 4 <= n; i += 4) {
        c ^= static_cast<std::uint32_t>(bytes[i]) |
             (static_cast<std::uint32_t>(bytes[i + 1]) << 8) |
             (static_cast<std::uint32_t>(bytes[i + 2]) << 16) |
             (static_cast<std::uint32_t>(bytes[i + 3]) << 24);
        c = k_tables[3][c & 0xff] ^ k_tables[2][(c >> 8) & 0xff] ^ k_tables[1][(c >> 16) & 0xff] ^
            k_tables[0][c >> 24];
    }
    for (; i < n; ++i)
        c = k_tables[0][(c ^ bytes[i]) & 0xff] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

}  // namespace pmc::codec

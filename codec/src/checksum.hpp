#pragma once
// CRC-32 (IEEE 802.3 polynomial, reflected), guarding the header and every LOD chunk so that
// corruption is reported as an error instead of decoding to a wrong mesh.

#include <cstdint>
#include <span>

namespace pmc::codec {

std::uint32_t crc32(std::span<const std::uint8_t> bytes);

}  // namespace pmc::codec

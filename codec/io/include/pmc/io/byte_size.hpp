#pragma once
// Byte sizes as people type them on the command line: "4096", "50k" (50,000), "50Ki" (51,200),
// "3M", "3Mi", "1G", "1Gi". Used by pmc, pmc-get and pmcd (flags and configuration).

#include <cstdint>
#include <string_view>

#include "pmc/codec/status.hpp"

namespace pmc::io {

// Parses a non-negative byte count: decimal digits, then optionally a unit (k or K = 10^3,
// M = 10^6, G = 10^9; with a trailing i, powers of 1024: Ki, Mi, Gi) and an optional B
// ("50KiB"). No spaces, signs or fractions. Fails with invalid_argument naming the text and the
// problem (empty, negative, not a number, unknown unit, too large for 64 bits).
Result<std::uint64_t> parse_byte_size(std::string_view text);

}  // namespace pmc::io

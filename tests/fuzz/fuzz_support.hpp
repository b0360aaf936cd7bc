#pragma once
// What the libFuzzer targets share: a check that stops the run (abort, which libFuzzer reports
// as a finding with the input that caused it), the checksum rewriting that lets mutated streams
// reach the parsers behind the CRCs, and the exact round-trip comparison.

#include <cstdint>
#include <span>
#include <vector>

#include "pmc/codec/codec.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::fuzz {

// Prints `what` and aborts when `condition` is false: a broken promise of the code under test.
void check(bool condition, const char* what);

// Rewrites the stream's header CRC and every complete chunk's CRC to match the bytes, using the
// codec's own header reader and writer (format.hpp), so that they follow the format as it
// changes. A stream whose header does not parse (before its CRC) is left as it is. Without this
// almost every mutation would stop at a checksum mismatch.
void rewrite_checksums(std::vector<std::uint8_t>& stream);

// The decoder's promise on a stream it accepted: a valid mesh (validate_mesh) with the counts
// the LOD table gives for the LOD it reached.
void check_decoded(const codec::Decoded& decoded);

// The codec's round-trip promise: `decoded` (the whole stream of `encoded`) has the polygons of
// `original` as oriented cycles, and every vertex within half a cell of its original.
void check_round_trip(const Mesh& original, const codec::Encoded& encoded, const Mesh& decoded);

}  // namespace pmc::fuzz

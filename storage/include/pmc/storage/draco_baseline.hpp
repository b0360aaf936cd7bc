#pragma once
// The size baseline: what Draco's mesh compression needs for the same mesh. Positions only,
// quantized to the same bits as pmc, polygons triangulated as fans (Draco stores triangles),
// default edgebreaker settings at the given compression level. Thread-safe (no shared state).

#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

#include <cstdint>

namespace pmc::storage {

inline constexpr int k_draco_default_level = 7;

struct DracoSize {
    std::uint64_t bytes = 0;
    double encode_seconds = 0;
    double decode_seconds = 0;  // decoding the bytes back (checks they decode, and times it)
};

// invalid_argument for quantization_bits outside 1..30 or compression_level outside 0..10 or
// a mesh without faces; internal when Draco itself fails (its message is kept).
Result<DracoSize> draco_compressed_size(const pmc::Mesh& mesh, int quantization_bits,
                                        int compression_level = k_draco_default_level);

// The same, and what a Draco user gets back: the decoded triangles (positions as Draco
// dequantizes them; Draco may renumber and drop vertices no face uses). `pmc bench --rd`
// measures that mesh's distance to the input.
struct DracoRoundTrip {
    DracoSize size;
    pmc::Mesh decoded;
};
Result<DracoRoundTrip> draco_round_trip(const pmc::Mesh& mesh, int quantization_bits,
                                        int compression_level = k_draco_default_level);

}  // namespace pmc::storage

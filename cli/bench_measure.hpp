#pragma once
// One row of `pmc bench`: what pmc and Draco need for one mesh file, and how long they take.
// Sizes are deterministic; times are medians over `runs` repetitions (std::chrono::steady_clock,
// the codec call alone: reading the file and converting the mesh for Draco are not timed).

#include "polygon_edge_cost.hpp"

#include "pmc/codec/codec.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pmc::cli {

struct BenchOptions {
    int bits = codec::k_default_bits;  // quantization bits per axis, for pmc and Draco alike
    int runs = 3;                      // repetitions of every timed call
    bool exact_positions = false;      // pmc keeps every coordinate bit for bit
};

// The Draco levels every row reports; the last is the one pmc is compared with.
inline constexpr int k_bench_draco_levels[] = {7, 10};
inline constexpr int k_bench_reference_draco_level = 10;

struct PmcMeasure {
    std::uint32_t lods = 0;
    std::uint64_t bytes = 0;
    // The encoder's: header and base mesh bytes, symbol and residual bits, and the restore
    // LOD's figures (a mesh that is not a 2-manifold, or exact positions).
    codec::EncodeStats stats;
    double encode_seconds = 0;
    double decode_seconds = 0;
};

struct DracoMeasure {
    int level = 0;
    std::uint64_t bytes = 0;
    double encode_seconds = 0;
    double decode_seconds = 0;
};

struct BenchRow {
    std::filesystem::path path;
    std::string label;                 // how the tables name the file (relative to its scan root)
    std::optional<std::string> error;  // set when any step failed; the fields after it may be 0
    bool read = false;  // the file parsed as a mesh (vertices..face_degrees are valid)
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    std::map<std::uint32_t, std::uint64_t> face_degrees;  // degree -> faces
    PmcMeasure pmc;
    std::vector<DracoMeasure> draco;  // one per k_bench_draco_levels, in that order
    AddedEdgeFlags added_edges;
    std::uint64_t polygon_restore_bytes = 0;  // added_edge_flag_bytes(added_edges)

    bool polygonal() const { return !face_degrees.empty() && face_degrees.rbegin()->first > 3; }
    const DracoMeasure& reference_draco() const;
    // Draco at the reference level plus what restoring the polygons costs.
    std::uint64_t draco_with_polygons_bytes() const;
    // pmc bytes / draco_with_polygons_bytes(); only for rows without error.
    double ratio() const;
};

// Reads, encodes and decodes `path` with pmc, compresses it with Draco at every bench level,
// and measures the polygon-restoring cost. Never throws on bad data: a failure is recorded in
// the row's error (prefixed with the step that failed) and the row is returned.
BenchRow measure_mesh(const std::filesystem::path& path, const std::string& label,
                      const BenchOptions& options);

// "step (code): message": how a bench row records the step that failed.
std::string describe_failure(const std::string& step, const Error& error);

// The median of `values` (mean of the middle two for an even count); 0 for none.
double median(std::vector<double> values);

}  // namespace pmc::cli

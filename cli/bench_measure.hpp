#pragma once
// One row of `pmc bench`: what pmc and Draco need for one mesh file, and how long they take.
// Sizes are deterministic; times are medians over `runs` repetitions (std::chrono::steady_clock,
// the codec call alone: reading the file and converting the mesh for Draco are not timed).
// A mesh with attributes (Mesh::attributes) is measured twice: positions only (its attributes and
// metadata lines dropped, so the positions-only figures mean the same for every mesh), and with
// its attributes, pmc's full stream against Draco level 10 holding the same attributes at the
// same quantization (storage::draco_attribute_size).

#include "attribute_options.hpp"
#include "polygon_edge_cost.hpp"

#include "pmc/codec/codec.hpp"
#include "pmc/storage/draco_baseline.hpp"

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
    AttributePrecision attributes;     // pmc's and Draco's attribute quantization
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
    double encode_cpu_seconds = 0;  // of every thread of the process, during the encode
    double decode_seconds = 0;
    // The same encode without the per-LOD distortion measurement (pmc encode --no-distortion),
    // for the positions-only row: what the measurement costs.
    double encode_seconds_without_distortion = 0;
    double encode_cpu_seconds_without_distortion = 0;
    std::uint64_t bytes_without_distortion = 0;
};

struct DracoMeasure {
    int level = 0;
    std::uint64_t bytes = 0;
    double encode_seconds = 0;
    double decode_seconds = 0;
};

// A mesh with attributes: pmc's full stream (stats.attribute_bytes its attributes' share)
// against Draco at the reference level with the same attributes (in_draco: where each went).
struct AttributeMeasure {
    PmcMeasure pmc;
    DracoMeasure draco;
    std::vector<storage::DracoAttributeUse> in_draco;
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
    std::uint64_t polygon_restore_bytes = 0;          // added_edge_flag_bytes(added_edges)
    std::size_t attribute_count = 0;                  // the file's attributes (Mesh::attributes)
    std::optional<AttributeMeasure> with_attributes;  // measured when attribute_count > 0

    bool polygonal() const { return !face_degrees.empty() && face_degrees.rbegin()->first > 3; }
    const DracoMeasure& reference_draco() const;
    // Draco at the reference level plus what restoring the polygons costs.
    std::uint64_t draco_with_polygons_bytes() const;
    // pmc bytes / draco_with_polygons_bytes(); only for rows without error.
    double ratio() const;
    // With attributes: Draco's bytes plus what restoring the polygons costs, and pmc's full
    // stream over that; only for rows without error that have with_attributes.
    std::uint64_t draco_attributes_with_polygons_bytes() const;
    double attribute_ratio() const;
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

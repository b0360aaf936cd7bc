#pragma once
// `pmc bench --rd`: rate against distortion. For one mesh, every LOD of pmc's stream (the
// bytes of its prefix against its distance to the input, with its polygons triangulated as
// they follow the surface and as plain fans) beside the ladder a user would build instead
// (rd_ladder.hpp), and at each budget, a share of the one-file Draco size, the RMS distance of
// the finest pmc LOD that fits over that of the best rung that fits.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rd_ladder.hpp"

#include "pmc/codec/codec.hpp"
#include "pmc/codec/distance.hpp"

namespace pmc::cli {

// The budgets of the summary, as shares of the one-file Draco size.
inline constexpr double k_rd_budgets[] = {0.01, 0.02, 0.04, 0.08, 0.16, 0.32, 0.64, 1.0};
inline constexpr int k_rd_draco_level = 10;

struct RdOptions {
    int bits = codec::k_default_bits;  // pmc and Draco alike
    std::uint32_t samples = 100000;    // area samples per surface for every distance
    bool plain_decimation = false;     // pmc without its error gate (EncodeOptions)
};

struct RdLod {
    std::uint64_t bytes = 0;  // the prefix that decodes to this LOD
    std::uint64_t vertices = 0, faces = 0;
    codec::SurfaceDistance surface;                // triangulated as Triangulation::surface
    codec::SurfaceDistance fan;                    // triangulated as fans
    std::optional<codec::SurfaceDistance> stored;  // what the stream's LOD table holds
};

struct RdBudget {
    double share = 0;                     // of the one-file Draco size
    std::uint64_t bytes = 0;              // share * that size, rounded down
    std::optional<std::size_t> lod;       // pmc's finest LOD within the bytes
    std::optional<std::size_t> rung;      // the rung of least RMS within the bytes
    std::optional<double> ratio() const;  // pmc RMS / rung RMS (infinite when the rung's is 0)
    double pmc_rms = 0, rung_rms = 0;
};

struct RdRow {
    std::filesystem::path path;
    std::string label;
    std::optional<std::string> error;  // the step that failed; the rest may be empty
    std::uint64_t vertices = 0, faces = 0;
    std::size_t attributes_left_out = 0;  // the file's attributes, which neither side codes
    std::vector<RdLod> lods;              // coarsest first
    std::vector<LadderRung> ladder;       // coarsest first, the last is the one-file Draco
    std::vector<RdBudget> budgets;        // one per k_rd_budgets
    std::uint64_t one_file_bytes() const { return ladder.empty() ? 0 : ladder.back().bytes; }
};

// Never throws on bad data: a failure is recorded in the row's error.
RdRow measure_rd(const std::filesystem::path& path, const std::string& label,
                 const RdOptions& options);

}  // namespace pmc::cli

#pragma once
// The baseline of `pmc bench --rd`: what a user would build instead of a progressive stream.
// The mesh is simplified with OpenMesh's Decimater (quadric error priority, ModQuadric, with a
// normal-flip guard, ModNormalFlipping) to each fraction of its vertices, every level from the
// input, and each level is stored as its own Draco file (the given level and quantization
// bits). The full mesh in one Draco file is the last rung. Each rung's decoded Draco mesh is
// measured against the input with the same distance code pmc's LODs are (distance.hpp).

#include <cstdint>
#include <vector>

#include "pmc/codec/distance.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::cli {

// The rungs' target vertex fractions; 1.0 is the input itself.
inline constexpr double k_ladder_fractions[] = {0.01, 0.02, 0.04, 0.08, 0.16, 0.32, 0.64, 1.0};

struct LadderRung {
    double fraction = 0;  // of the input's used vertices
    std::uint64_t vertices = 0, faces = 0;
    std::uint64_t bytes = 0;  // the Draco file
    codec::SurfaceDistance distance;
};

// invalid_argument for a mesh without faces; non_manifold (the validator's message) for a mesh
// that is not a 2-manifold surface, which OpenMesh cannot hold; internal when OpenMesh or
// Draco fail. Polygons
// are triangulated along the surface (Triangulation::surface; where a diagonal would repeat an
// edge, as a fan from a corner where none does) before simplification; vertices no face uses
// are left out. Rungs that would have fewer than 4 vertices are skipped.
Result<std::vector<LadderRung>> build_ladder(const Mesh& input, int bits, int draco_level,
                                             const codec::DistanceOptions& distance);

}  // namespace pmc::cli

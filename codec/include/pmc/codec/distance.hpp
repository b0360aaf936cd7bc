#pragma once
// How far apart two surfaces are: a METRO-style symmetric surface distance, sampled. Points
// are drawn on each surface in proportion to area (stratified, from a fixed seed, so the same
// meshes give the same figures); each point's distance to the other surface is exact (a
// bounding-volume hierarchy, triangle_bvh.hpp). RMS is over the area samples, the maximum
// (sampled Hausdorff distance) over those and the vertices too. Both directions are measured
// and the larger figure of each kind is reported. Distances are relative to the diagonal of
// the reference's bounding box. Polygons are triangulated first, by the given rule
// (triangulate.hpp).
//
// This is what the encoder stores per LOD (codec.hpp, LodInfo) and what `pmc bench --rd`
// compares with. Work: O((F_a + F_b) + samples * log F) per call.

#include <cstdint>

#include "pmc/codec/mesh.hpp"
#include "pmc/codec/triangulate.hpp"

namespace pmc::codec {

struct SurfaceDistance {
    double rms = 0;        // root mean square distance, relative to the bounding-box diagonal
    double hausdorff = 0;  // sampled maximum distance, relative likewise

    bool operator==(const SurfaceDistance&) const = default;
};

struct DistanceOptions {
    std::uint32_t samples = 200000;  // area samples on each surface
    Triangulation triangulation = Triangulation::surface;
};

// The distance between `reference` and `other` (its bounding box is the reference's). Both zero
// when the reference has no face, or its bounding box has no extent; a mesh without faces
// against one with faces is infinitely far.
SurfaceDistance surface_distance(const Mesh& reference, const Mesh& other,
                                 const DistanceOptions& options = {});

}  // namespace pmc::codec

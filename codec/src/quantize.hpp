#pragma once
// The integer grid of Section 3: q bits per axis on one cubic grid over the bounding box.
// step = max_side / 2^q; cell = floor((p - min) / step) clamped to [0, 2^q - 1]; a cell is
// reconstructed at its centre, so every vertex lands within half a cell of its input.

#include <span>
#include <vector>

#include "halfedge_mesh.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::codec {

struct Grid {
    Vec3d min{0, 0, 0};
    double step = 1.0;
    int bits = 12;

    Vec3d cell_centre(const IVec3& cell) const {
        return {min[0] + (cell[0] + 0.5) * step, min[1] + (cell[1] + 0.5) * step,
                min[2] + (cell[2] + 0.5) * step};
    }
};

Grid make_grid(std::span<const Vec3d> positions, int bits);
std::vector<IVec3> quantize(std::span<const Vec3d> positions, const Grid& grid);

}  // namespace pmc::codec

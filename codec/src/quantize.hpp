#pragma once
// The integer grid of Section 3: q bits per axis on one cubic grid over the bounding box, its
// 2^q nodes per axis spanning the box's longest side: step = max_side / (2^q - 1), node index
// round((p - min) / step) clamped to [0, 2^q - 1], reconstructed at min + index * step. Every
// vertex lands within half a step of its input, and the box's extremes (the planes of a CAD
// part's outer faces, a mesh whose points all coincide) exactly.
//
// Adaptive quantization (Section 5.2) drops low bits: at `coarsening` r a coordinate c stands
// for the nodes c * 2^r .. c * 2^r + 2^r - 1 and is reconstructed at their middle.
//
// A box wider than the largest double (its points finite) overflows min + n * step: such a
// node is computed halved, 2 * (min / 2 + n * (step / 2)), where nothing overflows; halving and
// doubling are exact. A node that overflows even so (on an axis narrower than the box's
// longest side the grid reaches past the box, or in a forged stream) is the largest finite
// double of its sign, so that a decoded mesh is always finite.

#include <cmath>
#include <span>
#include <vector>

#include "bounding_box.hpp"
#include "halfedge_mesh.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::codec {

struct Grid {
    Vec3d min{0, 0, 0};
    double step = 1.0;
    int bits = 12;
    int coarsening = 0;  // low bits dropped (adaptive quantization)

    // Exact powers of two and half-integers, then one product and one sum per axis: the same
    // bits on every platform.
    Vec3d position(const IVec3& cell) const {
        const double scale = static_cast<double>(1u << coarsening);
        const double middle = (scale - 1) / 2;
        return {node(0, cell[0] * scale + middle), node(1, cell[1] * scale + middle),
                node(2, cell[2] * scale + middle)};
    }

    // The position of node n (a whole or half-integer index) on an axis.
    double node(int axis, double n) const {
        const double at = min[axis] + n * step;
        return std::isfinite(at) ? at : overflowed_node(axis, n);
    }

  private:
    double overflowed_node(int axis, double n) const;
};

// The grid of `bits` over `box` (bounding_box() of the positions).
Grid make_grid(const BoundingBox& box, int bits);
std::vector<IVec3> quantize(std::span<const Vec3d> positions, const Grid& grid);

}  // namespace pmc::codec

#pragma once
// Geometry whose results do not depend on the mesh's scale (the surface triangulation's
// choices, relative distances) overflows or vanishes at extreme scales all the same: beyond
// about 1e77 the squares and fourth powers of coordinates exceed the double range, below
// 1e-77 they vanish. Such code measures a polygon or a surface multiplied by unit_scale():
// a power of two, so every product and comparison is that at scale 1, exactly.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "pmc/codec/mesh.hpp"

namespace pmc::codec {

// The power of two that brings `largest`, the largest magnitude among some coordinates, near
// 1 when it lies outside [2^-200, 2^200]; 1 within that range (where nothing overflows, so
// the usual meshes are measured as they are), for 0 and for a value that is not finite.
inline double unit_scale(double largest) {
    if (!(largest > 0) || !std::isfinite(largest) || (largest >= 0x1p-200 && largest <= 0x1p200))
        return 1;
    return std::ldexp(1.0, -std::ilogb(largest));
}

// The largest magnitude among the coordinates of the points `indices` names.
inline double largest_magnitude(std::span<const Vec3d> points,
                                std::span<const std::uint32_t> indices) {
    double largest = 0;
    for (const std::uint32_t v : indices) {
        for (const double c : points[v])
            largest = std::max(largest, std::abs(c));
    }
    return largest;
}

}  // namespace pmc::codec

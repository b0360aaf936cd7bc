#pragma once
// The axis-aligned box around a set of points: the quantization grid's extent, the adaptive
// quantization's volume, the distortion's diagonal and the Morton codes of the distance
// hierarchy all start from it.

#include <algorithm>
#include <span>

#include "pmc/codec/mesh.hpp"

namespace pmc::codec {

struct BoundingBox {
    Vec3d lo{0, 0, 0}, hi{0, 0, 0};

    // A box around p alone.
    static BoundingBox around(const Vec3d& p) { return {p, p}; }

    void extend(const Vec3d& p) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
        }
    }
};

// The smallest box holding every point; the zero box at the origin when there are none.
inline BoundingBox bounding_box(std::span<const Vec3d> points) {
    if (points.empty())
        return {};
    BoundingBox box = BoundingBox::around(points[0]);
    for (const Vec3d& p : points)
        box.extend(p);
    return box;
}

}  // namespace pmc::codec

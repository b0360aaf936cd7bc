#include "quantize.hpp"

#include <algorithm>
#include <cmath>

namespace pmc::codec {

Grid make_grid(std::span<const Vec3d> positions, int bits) {
    Grid grid;
    grid.bits = bits;
    if (positions.empty())
        return grid;
    Vec3d lo = positions[0], hi = positions[0];
    for (const Vec3d& p : positions) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
        }
    }
    const double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    grid.min = lo;
    // A box of no size (one point, or points that all coincide) still needs a positive step;
    // every vertex is node 0, at min exactly, whatever the step.
    const double step = side / static_cast<double>((1u << bits) - 1);
    grid.step = step > 0 ? step : 1.0;
    return grid;
}

std::vector<IVec3> quantize(std::span<const Vec3d> positions, const Grid& grid) {
    const std::int32_t top = static_cast<std::int32_t>((1u << grid.bits) - 1);
    std::vector<IVec3> cells(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
            const double c = std::floor((positions[i][a] - grid.min[a]) / grid.step + 0.5);
            cells[i][a] = static_cast<std::int32_t>(std::clamp(c, 0.0, static_cast<double>(top)));
        }
    }
    return cells;
}

}  // namespace pmc::codec

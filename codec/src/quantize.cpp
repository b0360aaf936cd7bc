#include "quantize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pmc::codec {

Grid make_grid(const BoundingBox& box, int bits) {
    Grid grid;
    grid.bits = bits;
    const Vec3d& lo = box.lo;
    const Vec3d& hi = box.hi;
    const double side = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    grid.min = lo;
    const double nodes = static_cast<double>((1u << bits) - 1);
    // A box of no size (one point, or points that all coincide) still needs a positive step;
    // every vertex is node 0, at min exactly, whatever the step. A box wider than the largest
    // double is measured halved.
    const double step =
        std::isfinite(side)
            ? side / nodes
            : std::max({hi[0] / 2 - lo[0] / 2, hi[1] / 2 - lo[1] / 2, hi[2] / 2 - lo[2] / 2}) /
                  (nodes / 2);
    grid.step = step > 0 ? step : 1.0;
    return grid;
}

std::vector<IVec3> quantize(std::span<const Vec3d> positions, const Grid& grid) {
    const std::int32_t top = static_cast<std::int32_t>((1u << grid.bits) - 1);
    std::vector<IVec3> cells(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
            double offset = (positions[i][a] - grid.min[a]) / grid.step;
            if (!std::isfinite(offset))  // a box wider than the largest double: halved
                offset = (positions[i][a] / 2 - grid.min[a] / 2) / (grid.step / 2);
            const double c = std::floor(offset + 0.5);
            cells[i][a] = static_cast<std::int32_t>(std::clamp(c, 0.0, static_cast<double>(top)));
        }
    }
    return cells;
}

double Grid::overflowed_node(int axis, double n) const {
    const double halved = min[axis] / 2 + n * (step / 2);
    const double doubled = 2 * halved;
    if (std::isfinite(doubled))
        return doubled;
    constexpr double k_largest = std::numeric_limits<double>::max();
    return halved > 0 ? k_largest : -k_largest;
}

}  // namespace pmc::codec

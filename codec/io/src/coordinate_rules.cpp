#include "coordinate_rules.hpp"

namespace pmc::io::detail {

std::string coordinate_problem(const Vec3d& position) {
    static constexpr const char* k_axis[] = {"x", "y", "z"};
    for (int axis = 0; axis < 3; ++axis) {
        const double value = position[static_cast<std::size_t>(axis)];
        if (std::isnan(value))
            return std::string("coordinate ") + k_axis[axis] + " is NaN";
        if (std::isinf(value))
            return std::string("coordinate ") + k_axis[axis] + " is infinite";
    }
    return {};
}

}  // namespace pmc::io::detail

#include "face_rules.hpp"

#include <algorithm>

namespace pmc::io::detail {

namespace {

constexpr std::size_t k_quadratic_limit = 16;

std::string repeat_problem(std::uint32_t vertex, std::uint32_t index_base) {
    return "face uses vertex " + std::to_string(std::uint64_t{vertex} + index_base) + " twice";
}

}  // namespace

std::string FaceRules::slow_problem(std::span<const std::uint32_t> face, std::uint32_t index_base) {
    if (face.size() < 3) {
        return "face has " + std::to_string(face.size()) + " vertices; at least 3 are needed";
    }
    if (face.size() <= k_quadratic_limit) {
        for (std::size_t i = 0; i < face.size(); ++i) {
            for (std::size_t j = i + 1; j < face.size(); ++j) {
                if (face[i] == face[j]) {
                    return repeat_problem(face[i], index_base);
                }
            }
        }
        return {};
    }
    m_scratch.assign(face.begin(), face.end());
    std::sort(m_scratch.begin(), m_scratch.end());
    const auto repeat = std::adjacent_find(m_scratch.begin(), m_scratch.end());
    if (repeat != m_scratch.end()) {
        return repeat_problem(*repeat, index_base);
    }
    return {};
}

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

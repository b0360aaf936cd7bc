#pragma once
// The per-element rules every reader enforces while parsing (the manifold rules are the
// validator's): a face has at least 3 vertices and never repeats one, and coordinates are
// finite. The checks return the problem in words, or an empty string when the element is fine.

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "pmc/codec/mesh.hpp"

namespace pmc::io::detail {

class FaceRules {
  public:
    // Degree >= 3 and no vertex twice. Quadratic for small faces (the common case, no
    // allocation), sort-based beyond that so a hostile 10^6-gon stays O(d log d).
    // `index_base` is added to vertex numbers in the message (1 for OBJ, whose files count
    // from 1), so the message quotes the number as the file writes it.
    std::string problem(std::span<const std::uint32_t> face, std::uint32_t index_base = 0) {
        if (face.size() == 3) {
            if (face[0] != face[1] && face[1] != face[2] && face[0] != face[2])
                return {};
        }
        return slow_problem(face, index_base);
    }

  private:
    std::string slow_problem(std::span<const std::uint32_t> face, std::uint32_t index_base);

    std::vector<std::uint32_t> m_scratch;
};

// "coordinate y is NaN", "coordinate x is infinite", or empty.
std::string coordinate_problem(const Vec3d& position);

inline bool is_finite(const Vec3d& p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace pmc::io::detail

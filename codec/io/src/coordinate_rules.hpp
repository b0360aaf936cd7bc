#pragma once
// The per-element rule every reader enforces while parsing: coordinates are finite (a NaN or
// an infinity is not a position, and no grid can hold it). Faces have no rule of their own
// any more: any degree (0, 1, 2 vertices included) and repeated vertices are what files hold
// and are kept (mesh_file.hpp); an index must only name a vertex of the file.

#include <cmath>
#include <string>

#include "pmc/codec/mesh.hpp"

namespace pmc::io::detail {

// "coordinate y is NaN", "coordinate x is infinite", or empty.
std::string coordinate_problem(const Vec3d& position);

inline bool is_finite(const Vec3d& p) {
    return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace pmc::io::detail

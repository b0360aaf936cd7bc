#pragma once
// Building blocks the synthetic meshes share (synthetic.cpp, odd_meshes.cpp).

#include <cstdint>
#include <vector>

#include "pmc/codec/mesh.hpp"

namespace pmc::io::synthetic::detail {

inline std::uint32_t add_vertex(Mesh& mesh, const Vec3d& p) {
    mesh.positions.push_back(p);
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

// Appends `part` to `mesh`, moved by `offset`.
inline void append(Mesh& mesh, const Mesh& part, const Vec3d& offset) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    for (const Vec3d& p : part.positions) {
        mesh.positions.push_back({p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]});
    }
    std::vector<std::uint32_t> face;
    for (std::size_t f = 0; f < part.face_count(); ++f) {
        face.clear();
        for (std::uint32_t v : part.face(f))
            face.push_back(v + base);
        mesh.add_face(face);
    }
}

}  // namespace pmc::io::synthetic::detail

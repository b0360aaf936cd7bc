#pragma once
// The plain polygon mesh shared by the codec, the mesh files, the CLI and the daemon.
// Faces are stored compressed-row: face f uses face_indices[face_offsets[f] ..
// face_offsets[f+1]), its vertices in order (counter-clockwise seen from outside).
// Nothing here checks validity; see validate.hpp for the rules the codec accepts.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace pmc {

using Vec3d = std::array<double, 3>;

struct Mesh {
    std::vector<Vec3d> positions;
    std::vector<std::uint32_t> face_offsets{0};  // size face_count() + 1, first element 0
    std::vector<std::uint32_t> face_indices;

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
    std::size_t face_degree(std::size_t f) const { return face_offsets[f + 1] - face_offsets[f]; }
    std::span<const std::uint32_t> face(std::size_t f) const {
        return {face_indices.data() + face_offsets[f], face_degree(f)};
    }

    void add_face(std::span<const std::uint32_t> vertices) {
        face_indices.insert(face_indices.end(), vertices.begin(), vertices.end());
        face_offsets.push_back(static_cast<std::uint32_t>(face_indices.size()));
    }
    void add_face(std::initializer_list<std::uint32_t> vertices) {
        add_face(std::span<const std::uint32_t>(vertices.begin(), vertices.size()));
    }
    void clear() {
        positions.clear();
        face_offsets.assign(1, 0);
        face_indices.clear();
    }
};

}  // namespace pmc

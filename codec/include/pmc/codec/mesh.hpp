#pragma once
// The plain polygon mesh shared by the codec, the mesh files, the CLI and the daemon.
// Faces are stored compressed-row: face f uses face_indices[face_offsets[f] ..
// face_offsets[f+1]), its vertices in order (counter-clockwise seen from outside). A face may
// have any degree and repeat a vertex (files hold such faces; the codec keeps them apart from
// the surface it decimates). Lines and points are the files' other elements (OBJ `l` and `p`):
// kept so a file round-trips, never part of the surface.
// Nothing here checks validity; see validate.hpp for the surface the codec decimates.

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
    // Polylines of two or more vertices, compressed-row like the faces.
    std::vector<std::uint32_t> line_offsets{0};
    std::vector<std::uint32_t> line_indices;
    std::vector<std::uint32_t> point_indices;  // one vertex each

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
    std::size_t face_degree(std::size_t f) const { return face_offsets[f + 1] - face_offsets[f]; }
    std::span<const std::uint32_t> face(std::size_t f) const {
        return {face_indices.data() + face_offsets[f], face_degree(f)};
    }
    std::size_t line_count() const { return line_offsets.empty() ? 0 : line_offsets.size() - 1; }
    std::span<const std::uint32_t> line(std::size_t l) const {
        return {line_indices.data() + line_offsets[l], line_offsets[l + 1] - line_offsets[l]};
    }

    void add_face(std::span<const std::uint32_t> vertices) {
        face_indices.insert(face_indices.end(), vertices.begin(), vertices.end());
        face_offsets.push_back(static_cast<std::uint32_t>(face_indices.size()));
    }
    void add_face(std::initializer_list<std::uint32_t> vertices) {
        add_face(std::span<const std::uint32_t>(vertices.begin(), vertices.size()));
    }
    void add_line(std::span<const std::uint32_t> vertices) {
        line_indices.insert(line_indices.end(), vertices.begin(), vertices.end());
        line_offsets.push_back(static_cast<std::uint32_t>(line_indices.size()));
    }
    void clear() {
        positions.clear();
        face_offsets.assign(1, 0);
        face_indices.clear();
        line_offsets.assign(1, 0);
        line_indices.clear();
        point_indices.clear();
    }
};

}  // namespace pmc

// The odd meshes (synthetic.hpp): small, deterministic, one defect each, and one sphere that
// has them all among a few thousand regular faces (so the cut surface decimates over many LODs).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "pmc/io/synthetic.hpp"
#include "synthetic_parts.hpp"

namespace pmc::io::synthetic {
namespace {

using detail::add_vertex;
using detail::append;

// Two closed tetrahedra that share one vertex (a bow-tie vertex between two fans).
Mesh bowtie_tetrahedra() {
    Mesh mesh = tetrahedron();
    Mesh other = tetrahedron();
    append(mesh, other, {2, 0, 0});
    // Weld the second tetrahedron's vertex 1 (now 5) onto the first's vertex 0.
    for (std::uint32_t& v : mesh.face_indices) {
        if (v == 5)
            v = 0;
    }
    mesh.positions[5] = {5, 5, 5};  // left unused: a vertex no face uses is kept as it is
    return mesh;
}

// `pages` quads around one edge, alternately oriented so that every pair could be a surface.
Mesh book(int pages) {
    Mesh mesh;
    const std::uint32_t a = add_vertex(mesh, {0, 0, 0}), b = add_vertex(mesh, {0, 0, 1});
    for (int k = 0; k < pages; ++k) {
        const double c = std::cos(0.5 + 6.0 * k / pages), s = std::sin(0.5 + 6.0 * k / pages);
        const std::uint32_t p = add_vertex(mesh, {c, s, 0}), q = add_vertex(mesh, {c, s, 1});
        if (k % 2 == 0)
            mesh.add_face({a, p, q, b});
        else
            mesh.add_face({b, q, p, a});
    }
    return mesh;
}

// Two tetrahedra sharing an edge: four faces on it.
Mesh joined_tetrahedra() {
    Mesh mesh = tetrahedron();
    const std::uint32_t e = add_vertex(mesh, {2, 2, 2}), f = add_vertex(mesh, {2, -2, 0});
    mesh.add_face({0, 1, e});
    mesh.add_face({1, 0, f});
    mesh.add_face({0, e, f});
    mesh.add_face({e, 1, f});
    return mesh;
}

// A band of `n` quads closed with a half twist: no orientation is consistent.
Mesh mobius_strip(int n) {
    Mesh mesh;
    for (int i = 0; i < n; ++i) {
        const double t = 6.283185307179586 * i / n;
        const double w = 0.3 * std::cos(t / 2), h = 0.3 * std::sin(t / 2);
        add_vertex(mesh, {(1 + w) * std::cos(t), (1 + w) * std::sin(t), h});
        add_vertex(mesh, {(1 - w) * std::cos(t), (1 - w) * std::sin(t), -h});
    }
    const auto top = [](int i) { return static_cast<std::uint32_t>(2 * i); };
    const auto bottom = [](int i) { return static_cast<std::uint32_t>(2 * i + 1); };
    for (int i = 0; i + 1 < n; ++i)
        mesh.add_face({top(i), bottom(i), bottom(i + 1), top(i + 1)});
    mesh.add_face({top(n - 1), bottom(n - 1), top(0), bottom(0)});
    return mesh;
}

// A quad grid with every seventh face reversed.
Mesh flipped_grid() {
    Mesh grid = quad_grid(6, 5);
    Mesh mesh;
    mesh.positions = grid.positions;
    for (std::size_t f = 0; f < grid.face_count(); ++f) {
        std::vector<std::uint32_t> face(grid.face(f).begin(), grid.face(f).end());
        if (f % 7 == 3)
            face = {face.rbegin(), face.rend()};
        mesh.add_face(face);
    }
    return mesh;
}

// A closed sphere with faces repeated: one the same way, one reversed, one three times.
Mesh duplicate_faces() {
    Mesh mesh = triangle_sphere(1);
    const std::vector<std::uint32_t> same(mesh.face(3).begin(), mesh.face(3).end());
    const std::vector<std::uint32_t> reversed(mesh.face(7).rbegin(), mesh.face(7).rend());
    const std::vector<std::uint32_t> thrice(mesh.face(11).begin(), mesh.face(11).end());
    mesh.add_face(same);
    mesh.add_face(reversed);
    mesh.add_face(thrice);
    mesh.add_face(thrice);
    return mesh;
}

// Faces no surface holds: a vertex twice (adjacent and not), two vertices, one, none.
Mesh degenerate_faces() {
    Mesh mesh = tetrahedron();
    const std::uint32_t e = add_vertex(mesh, {0, 0, 3});
    mesh.add_face({0, 1, 1, 2});
    mesh.add_face({0, e, 1, e, 2});
    mesh.add_face({3, e});
    mesh.add_face({e});
    mesh.add_face(std::span<const std::uint32_t>{});
    mesh.add_face({e, e, e});
    return mesh;
}

// A quad grid with polylines (one along its border, one through space) and points, one of
// them a vertex that only the point uses.
Mesh points_and_lines() {
    Mesh mesh = quad_grid(4, 3);
    const std::uint32_t far = add_vertex(mesh, {9, 9, 9});
    const std::uint32_t other = add_vertex(mesh, {-3, 2, 1});
    mesh.add_line(std::vector<std::uint32_t>{0, 1, 2, 3, 4});
    mesh.add_line(std::vector<std::uint32_t>{far, other});
    mesh.add_line(std::vector<std::uint32_t>{4, far, 4});
    mesh.point_indices = {far, 7, 7, other, 0};
    return mesh;
}

// A subdivided sphere carrying every defect above: fins on edges (3 faces), a bow-tie cone,
// flipped faces, a duplicate, loose faces, a line and a point.
Mesh odd_sphere() {
    Mesh mesh = triangle_sphere(4);
    const std::size_t faces = mesh.face_count();
    for (std::size_t f = 0; f < faces; f += 97) {  // fins
        const auto face = mesh.face(f);
        const std::uint32_t a = face[0], b = face[1];
        const Vec3d& p = mesh.positions[a];
        const std::uint32_t tip = add_vertex(mesh, {p[0] * 1.3, p[1] * 1.3, p[2] * 1.3});
        mesh.add_face({a, b, tip});
    }
    for (std::size_t f = 50; f < faces; f += 211) {  // flipped
        std::vector<std::uint32_t> face(mesh.face(f).begin(), mesh.face(f).end());
        std::reverse(face.begin(), face.end());
        std::copy(face.begin(), face.end(), mesh.face_indices.begin() + mesh.face_offsets[f]);
    }
    {  // a cone touching the sphere at vertex 0 only
        const Vec3d& p = mesh.positions[0];
        const std::uint32_t c1 = add_vertex(mesh, {p[0] * 1.5 + 0.1, p[1] * 1.5, p[2] * 1.5});
        const std::uint32_t c2 = add_vertex(mesh, {p[0] * 1.5, p[1] * 1.5 + 0.1, p[2] * 1.5});
        const std::uint32_t c3 = add_vertex(mesh, {p[0] * 1.5, p[1] * 1.5, p[2] * 1.5 + 0.1});
        mesh.add_face({0, c1, c2});
        mesh.add_face({0, c2, c3});
        mesh.add_face({0, c3, c1});
        mesh.add_face({c1, c3, c2});
    }
    const std::vector<std::uint32_t> copy(mesh.face(5).begin(), mesh.face(5).end());
    mesh.add_face(copy);
    mesh.add_face({1, 2});
    mesh.add_face({3, 4, 3});
    mesh.add_line(std::vector<std::uint32_t>{10, 20, 30});
    mesh.point_indices = {40};
    return mesh;
}

}  // namespace

std::vector<NamedMesh> odd_meshes() {
    std::vector<NamedMesh> meshes;
    auto add = [&](std::string name, Mesh mesh) {
        meshes.push_back({std::move(name), std::move(mesh)});
    };
    add("bowtie_tetrahedra", bowtie_tetrahedra());
    add("book_3", book(3));
    add("book_4", book(4));
    add("joined_tetrahedra", joined_tetrahedra());
    add("mobius_strip_9", mobius_strip(9));
    add("flipped_grid", flipped_grid());
    add("duplicate_faces", duplicate_faces());
    add("degenerate_faces", degenerate_faces());
    add("points_and_lines", points_and_lines());
    add("odd_sphere", odd_sphere());
    return meshes;
}

}  // namespace pmc::io::synthetic

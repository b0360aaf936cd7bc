// The synthetic meshes with attributes (synthetic.hpp's attribute_meshes()): plain families of
// synthetic.cpp dressed with values computed from positions and face numbers, so that they are
// deterministic and every value is exactly representable in its type (f32 values are floats).

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "pmc/io/synthetic.hpp"
#include "synthetic_parts.hpp"

namespace pmc::io::synthetic {

namespace {

MeshAttribute attribute(std::string name, AttributeMeaning meaning, AttributeScope scope,
                        ScalarType type, std::vector<std::string> component_names,
                        std::uint32_t components) {
    MeshAttribute a;
    a.name = std::move(name);
    a.meaning = meaning;
    a.scope = scope;
    a.type = type;
    a.components = components;
    a.component_names = std::move(component_names);
    return a;
}

double as_float(double value) {
    return static_cast<double>(static_cast<float>(value));
}

double byte_of(double unit) {  // -1..1 -> 0..255
    return std::round((unit + 1.0) * 127.5);
}

Vec3d face_centroid(const Mesh& mesh, std::size_t f) {
    Vec3d c{0, 0, 0};
    for (const std::uint32_t v : mesh.face(f)) {
        for (std::size_t k = 0; k < 3; ++k)
            c[k] += mesh.positions[v][k];
    }
    for (double& value : c)
        value /= static_cast<double>(mesh.face_degree(f));
    return c;
}

Vec3d unit(const Vec3d& p) {
    const double length = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return {p[0] / length, p[1] / length, p[2] / length};
}

MeshAttribute vertex_colours(const Mesh& mesh) {
    MeshAttribute a = attribute("colour", AttributeMeaning::colour, AttributeScope::vertex,
                                ScalarType::u8, {"red", "green", "blue", "alpha"}, 4);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const Vec3d p = unit(mesh.positions[v]);
        a.values.insert(a.values.end(),
                        {byte_of(p[0]), byte_of(p[1]), byte_of(p[2]), v % 2 == 0 ? 255.0 : 128.0});
    }
    return a;
}

// Eight regions, one per octant of the face's centroid.
MeshAttribute face_colours(const Mesh& mesh) {
    static constexpr std::array<std::array<double, 3>, 8> k_palette = {{{230, 25, 75},
                                                                        {60, 180, 75},
                                                                        {255, 225, 25},
                                                                        {0, 130, 200},
                                                                        {245, 130, 48},
                                                                        {145, 30, 180},
                                                                        {70, 240, 240},
                                                                        {240, 50, 230}}};
    MeshAttribute a = attribute("colour", AttributeMeaning::colour, AttributeScope::face,
                                ScalarType::u8, {"red", "green", "blue"}, 3);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const Vec3d c = face_centroid(mesh, f);
        const std::size_t octant = (c[0] > 0 ? 1 : 0) + (c[1] > 0 ? 2 : 0) + (c[2] > 0 ? 4 : 0);
        a.values.insert(a.values.end(), k_palette[octant].begin(), k_palette[octant].end());
    }
    return a;
}

MeshAttribute vertex_normals(const Mesh& mesh) {
    MeshAttribute a = attribute("normal", AttributeMeaning::normal, AttributeScope::vertex,
                                ScalarType::f32, {"nx", "ny", "nz"}, 3);
    for (const Vec3d& p : mesh.positions) {
        for (const double value : unit(p))
            a.values.push_back(as_float(value));
    }
    return a;
}

// One normal per face (its centroid's direction, the sphere's flat shading), every corner of
// the face naming it: what an exporter writes for flat-shaded faces.
MeshAttribute flat_normals(const Mesh& mesh) {
    MeshAttribute a =
        attribute("vn", AttributeMeaning::normal, AttributeScope::corner, ScalarType::f32, {}, 3);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        for (const double value : unit(face_centroid(mesh, f)))
            a.values.push_back(as_float(value));
        for (std::size_t k = 0; k < mesh.face_degree(f); ++k)
            a.corners.push_back(static_cast<std::uint32_t>(f));
    }
    return a;
}

std::vector<MeshAttribute> custom_properties(const Mesh& mesh) {
    MeshAttribute confidence = attribute("confidence", AttributeMeaning::scalar,
                                         AttributeScope::vertex, ScalarType::f32, {}, 1);
    for (const Vec3d& p : mesh.positions)
        confidence.values.push_back(as_float(0.5 + 0.25 * std::sin(3.0 * p[0]) * p[2]));
    MeshAttribute face_type = attribute("face_type", AttributeMeaning::scalar, AttributeScope::face,
                                        ScalarType::i32, {}, 1);
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
        face_type.values.push_back(static_cast<double>(static_cast<int>(f % 7) - 3) * 1000.0);
    return {confidence, face_type};
}

// A label attribute whose faces take region_of(f) (-1 for none) among `labels`.
template <class Region>
MeshAttribute labels(const Mesh& mesh, const char* name, std::vector<std::string> texts,
                     Region&& region_of) {
    MeshAttribute a =
        attribute(name, AttributeMeaning::label, AttributeScope::face, ScalarType::i32, {}, 1);
    a.labels = std::move(texts);
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
        a.values.push_back(static_cast<double>(region_of(f)));
    return a;
}

// usemtl by centroid height (3 materials), g by quarter of the face numbers (the first 10
// faces in no group), s alternating in blocks of 50 faces.
std::vector<MeshAttribute> materials_and_groups(const Mesh& mesh) {
    const std::size_t faces = mesh.face_count();
    return {
        labels(mesh, "usemtl", {"metal", "rubber", "glass"},
               [&](std::size_t f) {
                   const double z = face_centroid(mesh, f)[2];
                   return z < -0.2 ? 0 : z < 0.2 ? 1 : 2;
               }),
        labels(mesh, "g", {"front", "left", "back", "right"},
               [&](std::size_t f) { return f < 10 ? -1 : static_cast<int>(f * 4 / faces); }),
        labels(mesh, "s", {"1", "off"}, [](std::size_t f) { return static_cast<int>(f / 50 % 2); }),
    };
}

std::vector<MetadataLine> metadata_lines() {
    return {{"mtllib", "materials.mtl"},
            {"comment", "TextureFile atlas.png"},
            {"obj_info", "made by pmc's synthetic meshes"}};
}

// A box [-1, 1]^3 of n x n quads on each side, welded along its edges, with each side's own
// chart in a 3 x 2 atlas: the texture coordinates of a vertex on an edge differ between its
// two sides (a seam), as an exporter's unwrapped box has them.
Mesh unwrapped_box(int n, MeshAttribute& texcoord) {
    struct Side {
        std::array<int, 3> normal, u, v;
    };
    static constexpr std::array<Side, 6> k_sides = {{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                                     {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                                                     {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},
                                                     {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                                                     {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},
                                                     {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}}};
    Mesh mesh;
    texcoord = attribute("texcoord", AttributeMeaning::texcoord, AttributeScope::corner,
                         ScalarType::f32, {}, 2);
    std::map<std::array<int, 3>, std::uint32_t> vertex_at;
    const double half = n / 2.0;
    for (std::size_t s = 0; s < k_sides.size(); ++s) {
        const Side& side = k_sides[s];
        const auto row0 = static_cast<std::uint32_t>(texcoord.rows());
        std::vector<std::uint32_t> ids;
        for (int j = 0; j <= n; ++j) {
            for (int i = 0; i <= n; ++i) {
                std::array<int, 3> q{};
                for (std::size_t k = 0; k < 3; ++k)
                    q[k] = (side.normal[k] > 0 ? n : 0) + i * side.u[k] + j * side.v[k];
                auto [it, inserted] = vertex_at.try_emplace(q, 0);
                if (inserted) {
                    it->second = detail::add_vertex(
                        mesh, {(q[0] - half) / half, (q[1] - half) / half, (q[2] - half) / half});
                }
                ids.push_back(it->second);
                const double cell_u = static_cast<double>(s % 3);
                const double cell_v = static_cast<double>(s / 3);
                texcoord.values.push_back(as_float((cell_u + static_cast<double>(i) / n) / 3.0));
                texcoord.values.push_back(as_float((cell_v + static_cast<double>(j) / n) / 2.0));
            }
        }
        const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const std::array<std::uint32_t, 4> local = {at(i, j), at(i + 1, j),
                                                            at(i + 1, j + 1), at(i, j + 1)};
                mesh.add_face({ids[local[0]], ids[local[1]], ids[local[2]], ids[local[3]]});
                for (const std::uint32_t l : local)
                    texcoord.corners.push_back(row0 + l);
            }
        }
    }
    return mesh;
}

Mesh with(Mesh mesh, std::vector<MeshAttribute> attributes) {
    for (MeshAttribute& a : attributes)
        mesh.attributes.push_back(std::move(a));
    return mesh;
}

}  // namespace

std::vector<NamedMesh> attribute_meshes() {
    std::vector<NamedMesh> meshes;
    const Mesh sphere = triangle_sphere(3);  // 1,280 triangles
    const Mesh torus = quad_torus(32, 16);   // 512 quads
    MeshAttribute texcoord;
    const Mesh box = unwrapped_box(8, texcoord);  // 384 quads
    meshes.push_back({"vertex_colours", with(sphere, {vertex_colours(sphere)})});
    meshes.push_back({"face_colours", with(sphere, {face_colours(sphere)})});
    meshes.push_back({"vertex_normals", with(sphere, {vertex_normals(sphere)})});
    meshes.push_back({"uv_seams", with(box, {texcoord})});
    meshes.push_back({"flat_normals", with(sphere, {flat_normals(sphere)})});
    meshes.push_back({"custom_properties", with(torus, custom_properties(torus))});
    meshes.push_back({"materials_and_groups", with(torus, materials_and_groups(torus))});
    Mesh metadata = triangle_sphere(2);  // 320 triangles
    metadata.metadata = metadata_lines();
    meshes.push_back({"metadata", std::move(metadata)});
    // In the order the PLY reader gives them back: vertex, face, then corner attributes.
    const std::vector<MeshAttribute> custom = custom_properties(box);
    std::vector<MeshAttribute> all = {vertex_colours(box), vertex_normals(box), custom[0],
                                      face_colours(box), custom[1]};
    for (MeshAttribute& label : materials_and_groups(box))
        all.push_back(std::move(label));
    all.push_back(texcoord);
    Mesh everything = with(box, std::move(all));
    everything.metadata = metadata_lines();
    meshes.push_back({"everything", std::move(everything)});
    return meshes;
}

}  // namespace pmc::io::synthetic

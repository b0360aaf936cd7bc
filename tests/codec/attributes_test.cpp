// Attributes through the codec (attribute_layout.hpp): every kind round-trips at the full LOD
// (integers exactly, quantized values within half a grid step, normals within a fraction of a
// degree, exact values bit for bit), every LOD before it carries the progressive ones with valid
// rows, last-LOD-only attributes appear at the last LOD alone, a geometry-only decode gives the
// same geometry without them, and a damaged stream gives an error or a valid mesh.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "attribute_compare.hpp"
#include "mesh_compare.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

constexpr double k_pi = 3.14159265358979323846;

MeshAttribute attribute(std::string name, AttributeMeaning meaning, AttributeScope scope,
                        ScalarType type, std::uint32_t components) {
    MeshAttribute a;
    a.name = std::move(name);
    a.meaning = meaning;
    a.scope = scope;
    a.type = type;
    a.components = components;
    return a;
}

Vec3d unit(const Vec3d& p) {
    const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return {p[0] / l, p[1] / l, p[2] / l};
}

// Per-vertex attributes of every kind a file has.
void add_vertex_attributes(Mesh& mesh) {
    MeshAttribute colour =
        attribute("colour", AttributeMeaning::colour, AttributeScope::vertex, ScalarType::u8, 4);
    colour.component_names = {"red", "green", "blue", "alpha"};
    MeshAttribute normal =
        attribute("normal", AttributeMeaning::normal, AttributeScope::vertex, ScalarType::f32, 3);
    MeshAttribute confidence = attribute("confidence", AttributeMeaning::scalar,
                                         AttributeScope::vertex, ScalarType::f32, 1);
    MeshAttribute index =
        attribute("index", AttributeMeaning::scalar, AttributeScope::vertex, ScalarType::i16, 1);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const Vec3d& p = mesh.positions[v];
        const Vec3d n = unit(p);
        for (int c = 0; c < 3; ++c)
            colour.values.push_back(std::floor((n[c] + 1) * 127.5));
        colour.values.push_back(v % 3 == 0 ? 255 : 128);
        for (int c = 0; c < 3; ++c)
            normal.values.push_back(static_cast<float>(n[c]));
        confidence.values.push_back(static_cast<float>(0.5 * n[2] + 0.001 * (v % 7)));
        index.values.push_back(static_cast<double>(static_cast<int>(v * 37 % 2000) - 1000));
    }
    mesh.attributes.push_back(std::move(colour));
    mesh.attributes.push_back(std::move(normal));
    mesh.attributes.push_back(std::move(confidence));
    mesh.attributes.push_back(std::move(index));
}

// Texture coordinates per corner with a seam where the longitude wraps, and three labelled
// regions of faces.
void add_face_attributes(Mesh& mesh) {
    MeshAttribute uv =
        attribute("vt", AttributeMeaning::texcoord, AttributeScope::corner, ScalarType::f32, 2);
    MeshAttribute region =
        attribute("usemtl", AttributeMeaning::label, AttributeScope::face, ScalarType::i32, 1);
    region.labels = {"middle", "top", "bottom"};
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const std::span<const std::uint32_t> face = mesh.face(f);
        std::vector<double> u;
        double z = 0;
        for (const std::uint32_t v : face) {
            const Vec3d n = unit(mesh.positions[v]);
            u.push_back(std::atan2(n[1], n[0]) / (2 * k_pi) + 0.5);
            z += n[2] / static_cast<double>(face.size());
        }
        const double lo = *std::min_element(u.begin(), u.end());
        const double hi = *std::max_element(u.begin(), u.end());
        for (std::size_t j = 0; j < face.size(); ++j) {
            const Vec3d n = unit(mesh.positions[face[j]]);
            uv.corners.push_back(static_cast<std::uint32_t>(uv.rows()));
            uv.values.push_back(static_cast<float>(hi - lo > 0.5 && u[j] < 0.5 ? u[j] + 1 : u[j]));
            uv.values.push_back(static_cast<float>(0.5 * n[2] + 0.5));
        }
        region.values.push_back(z > 0.3 ? 1 : z < -0.3 ? 2 : 0);
    }
    mesh.attributes.push_back(std::move(uv));
    mesh.attributes.push_back(std::move(region));
}

// Flat shading: every corner has its face's normal (a last-LOD-only attribute).
void add_flat_normals(Mesh& mesh) {
    MeshAttribute vn =
        attribute("vn", AttributeMeaning::normal, AttributeScope::corner, ScalarType::f32, 3);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const std::span<const std::uint32_t> face = mesh.face(f);
        const Vec3d& a = mesh.positions[face[0]];
        const Vec3d& b = mesh.positions[face[1]];
        const Vec3d& c = mesh.positions[face[2]];
        const Vec3d e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const Vec3d e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        const Vec3d n = unit({e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                              e1[0] * e2[1] - e1[1] * e2[0]});
        const auto row = static_cast<std::uint32_t>(vn.rows());
        for (int k = 0; k < 3; ++k)
            vn.values.push_back(static_cast<float>(n[k]));
        for (std::size_t j = 0; j < face.size(); ++j)
            vn.corners.push_back(row);
    }
    mesh.attributes.push_back(std::move(vn));
}

Mesh attributed_sphere() {
    Mesh mesh = io::synthetic::bumpy_sphere(3, 7);
    add_vertex_attributes(mesh);
    add_face_attributes(mesh);
    mesh.metadata = {{"mtllib", "sphere.mtl"}, {"comment", "made by the attribute test"}};
    return mesh;
}

// Every LOD before the last: the progressive attributes, in order, with a row for every element.
void expect_valid_lod_attributes(const Mesh& lod, const StreamInfo& info) {
    std::vector<const AttributeInfo*> progressive;
    for (const AttributeInfo& a : info.attributes) {
        if (a.progressive)
            progressive.push_back(&a);
    }
    ASSERT_EQ(lod.attributes.size(), progressive.size());
    for (std::size_t i = 0; i < lod.attributes.size(); ++i) {
        const MeshAttribute& a = lod.attributes[i];
        EXPECT_EQ(a.name, progressive[i]->name);
        switch (a.scope) {
            case AttributeScope::vertex:
                EXPECT_EQ(a.rows(), lod.vertex_count());
                break;
            case AttributeScope::face:
                EXPECT_EQ(a.rows(), lod.face_count());
                break;
            case AttributeScope::corner:
                ASSERT_EQ(a.corners.size(), lod.face_indices.size());
                for (const std::uint32_t r : a.corners)
                    EXPECT_TRUE(r == MeshAttribute::k_no_row || r < a.rows());
                break;
        }
        for (const double v : a.values)
            EXPECT_TRUE(std::isfinite(v));
    }
}

void expect_round_trip(const Mesh& mesh, const EncodeOptions& options) {
    auto encoded = encode(mesh, options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const StreamInfo& info = encoded->info;
    ASSERT_EQ(info.attributes.size(), mesh.attributes.size());
    EXPECT_EQ(info.metadata_lines, mesh.metadata.size());
    auto full = decode(encoded->bytes);
    ASSERT_TRUE(full.ok()) << full.error().message;
    EXPECT_TRUE(test::same_mesh_exactly(mesh, full->mesh, encoded->vertex_order, info.step));
    EXPECT_TRUE(test::same_attributes(mesh, full->mesh, encoded->vertex_order, info.attributes));
    for (std::size_t k = 0; k + 1 < info.lods.size(); ++k) {
        SCOPED_TRACE("LOD " + std::to_string(k));
        auto lod = decode(std::span(encoded->bytes).first(info.lods[k].byte_end));
        ASSERT_TRUE(lod.ok()) << lod.error().message;
        expect_valid_lod_attributes(lod->mesh, info);
    }
}

TEST(Attributes, EveryKindRoundTripsAtEveryLod) {
    expect_round_trip(attributed_sphere(), {});
}

TEST(Attributes, ExactAttributesRoundTripBitForBit) {
    EncodeOptions options;
    options.exact_attributes = true;
    const Mesh mesh = attributed_sphere();
    auto encoded = encode(mesh, options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    for (const AttributeInfo& a : encoded->info.attributes) {
        EXPECT_TRUE(a.coding == AttributeCoding::exact || a.coding == AttributeCoding::integer)
            << a.name;
    }
    expect_round_trip(mesh, options);
}

TEST(Attributes, CodingsFollowTheOptions) {
    EncodeOptions options;
    options.attribute_bits = 14;
    options.normal_bits = 8;
    auto encoded = encode(attributed_sphere(), options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const auto& a = encoded->info.attributes;
    ASSERT_EQ(a.size(), 6u);
    EXPECT_EQ(a[0].coding, AttributeCoding::integer);  // u8 colour
    EXPECT_EQ(a[1].coding, AttributeCoding::octahedral);
    EXPECT_EQ(a[1].bits, 8);
    EXPECT_EQ(a[2].coding, AttributeCoding::quantized);
    EXPECT_EQ(a[2].bits, 14);
    EXPECT_EQ(a[3].coding, AttributeCoding::integer);  // i16
    EXPECT_EQ(a[4].coding, AttributeCoding::quantized);
    for (const AttributeInfo& i : a)
        EXPECT_TRUE(i.progressive) << i.name;
    EXPECT_GT(encoded->stats.seam_edges, 0u);  // the texture seam and the region borders
    EXPECT_GT(encoded->stats.attribute_bytes, 0u);
    options.attribute_bits = 3;
    EXPECT_EQ(encode(attributed_sphere(), options).error().code, ErrorCode::invalid_argument);
}

TEST(Attributes, FlatNormalsAreCodedForTheLastLodOnly) {
    Mesh mesh = io::synthetic::triangle_sphere(3);
    add_flat_normals(mesh);
    auto encoded = encode(mesh);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    ASSERT_EQ(encoded->info.attributes.size(), 1u);
    EXPECT_FALSE(encoded->info.attributes[0].progressive);
    EXPECT_TRUE(encoded->info.lods.back().restores_input);
    EXPECT_EQ(encoded->stats.seam_edges, 0u);  // nothing is cut for it
    expect_round_trip(mesh, {});
}

TEST(Attributes, GeometryOnlyDecodeDropsThemAndKeepsTheGeometry) {
    const Mesh mesh = attributed_sphere();
    auto encoded = encode(mesh);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    DecodeLimits geometry;
    geometry.attributes = false;
    for (const LodInfo& lod : encoded->info.lods) {
        auto with = decode(std::span(encoded->bytes).first(lod.byte_end));
        auto without = decode(std::span(encoded->bytes).first(lod.byte_end), geometry);
        ASSERT_TRUE(with.ok() && without.ok());
        EXPECT_FALSE(with->mesh.attributes.empty());
        EXPECT_TRUE(without->mesh.attributes.empty());
        EXPECT_TRUE(without->mesh.metadata.empty());
        EXPECT_EQ(without->mesh.positions, with->mesh.positions);
        EXPECT_EQ(without->mesh.face_indices, with->mesh.face_indices);
    }
}

TEST(Attributes, PositionsOnlyStreamsCarryNone) {
    auto encoded = encode(io::synthetic::triangle_sphere(3));
    ASSERT_TRUE(encoded.ok());
    EXPECT_TRUE(encoded->info.attributes.empty());
    EXPECT_EQ(encoded->stats.attribute_bytes, 0u);
    for (const LodInfo& lod : encoded->info.lods)
        EXPECT_EQ(lod.attribute_bytes, 0u);
    Mesh with_metadata = io::synthetic::triangle_sphere(3);
    with_metadata.metadata = {{"comment", "only a comment"}};
    auto commented = encode(with_metadata);
    ASSERT_TRUE(commented.ok());
    auto decoded = decode(commented->bytes);
    ASSERT_TRUE(decoded.ok());
    EXPECT_EQ(decoded->mesh.metadata, with_metadata.metadata);
}

TEST(Attributes, NonManifoldMeshesKeepThemThroughTheCut) {
    for (io::synthetic::NamedMesh odd : io::synthetic::odd_meshes()) {
        SCOPED_TRACE(odd.name);
        Mesh& mesh = odd.mesh;
        MeshAttribute colour = attribute("colour", AttributeMeaning::colour, AttributeScope::vertex,
                                         ScalarType::u8, 3);
        for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
            for (int c = 0; c < 3; ++c)
                colour.values.push_back(static_cast<double>((v * (c + 3)) % 256));
        }
        MeshAttribute label =
            attribute("g", AttributeMeaning::label, AttributeScope::face, ScalarType::i32, 1);
        label.labels = {"even", "odd"};
        MeshAttribute corner =
            attribute("vt", AttributeMeaning::texcoord, AttributeScope::corner, ScalarType::f32, 2);
        for (std::size_t f = 0; f < mesh.face_count(); ++f) {
            label.values.push_back(f % 5 == 4 ? -1 : static_cast<double>(f % 2));
            for (std::size_t j = 0; j < mesh.face_degree(f); ++j) {
                corner.corners.push_back(j == 1 && f % 3 == 0
                                             ? MeshAttribute::k_no_row
                                             : static_cast<std::uint32_t>(corner.rows()));
                if (corner.corners.back() != MeshAttribute::k_no_row) {
                    corner.values.push_back(static_cast<float>(0.1 * j));
                    corner.values.push_back(static_cast<float>(0.01 * (f % 10)));
                }
            }
        }
        mesh.attributes = {colour, label, corner};
        expect_round_trip(mesh, {});
    }
}

// A bumpy sphere whose texture coordinates have one chart per value of chart_of(the face's
// barycentre): the cut opens the seams between them, and every LOD before the restore LOD has
// their sides as boundaries. Checks that the copies on the sides keep one position at every
// LOD (no crack), however the decimation and the lifting move the vertices around them, and
// returns each LOD's seams but the last's.
struct LodSeams {
    std::size_t corners = 0;  // boundary corners
    // The positions of the boundary vertices next to a junction, where three or more boundary
    // corners lie (seams meet there).
    std::set<std::array<double, 3>> beside_junctions;
};

template <typename ChartOf>
std::vector<LodSeams> seams_per_lod(ChartOf chart_of) {
    Mesh mesh = io::synthetic::bumpy_sphere(3, 11);
    MeshAttribute uv =
        attribute("vt", AttributeMeaning::texcoord, AttributeScope::corner, ScalarType::f32, 2);
    std::map<std::pair<std::uint32_t, int>, std::uint32_t> row_of;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        Vec3d centre{0, 0, 0};
        for (const std::uint32_t v : mesh.face(f)) {
            for (int k = 0; k < 3; ++k)
                centre[k] += mesh.positions[v][k];
        }
        const int chart = chart_of(centre);
        for (const std::uint32_t v : mesh.face(f)) {
            auto [it, added] =
                row_of.try_emplace({v, chart}, static_cast<std::uint32_t>(uv.rows()));
            if (added) {
                uv.values.push_back(static_cast<float>(0.25 * chart + 0.1 * mesh.positions[v][1]));
                uv.values.push_back(static_cast<float>(0.5 + 0.4 * mesh.positions[v][2]));
            }
            uv.corners.push_back(it->second);
        }
    }
    mesh.attributes = {uv};
    auto encoded = encode(mesh);
    EXPECT_TRUE(encoded.ok()) << encoded.error().message;
    if (!encoded.ok())
        return {};
    const auto& lods = encoded->info.lods;
    EXPECT_GT(lods.size(), 3u);
    std::vector<LodSeams> seams;
    for (std::size_t k = 0; k + 1 < lods.size(); ++k) {
        SCOPED_TRACE("LOD " + std::to_string(k));
        auto lod = decode(std::span(encoded->bytes).first(lods[k].byte_end));
        EXPECT_TRUE(lod.ok()) << lod.error().message;
        if (!lod.ok())
            return {};
        const Mesh& m = lod->mesh;
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
        for (std::size_t f = 0; f < m.face_count(); ++f) {
            const auto face = m.face(f);
            for (std::size_t j = 0; j < face.size(); ++j)
                ++edges[{face[j], face[(j + 1) % face.size()]}];
        }
        auto at = [&](std::uint32_t v) {
            return std::array<double, 3>{m.positions[v][0], m.positions[v][1], m.positions[v][2]};
        };
        std::map<std::array<double, 3>, int> boundary_at;
        std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;
        for (const auto& [edge, count] : edges) {
            if (edges.count({edge.second, edge.first}) == 0)
                boundary.push_back(edge);
        }
        for (const auto& edge : boundary)
            ++boundary_at[at(edge.first)];
        EXPECT_FALSE(boundary.empty());
        LodSeams lod_seams;
        lod_seams.corners = boundary.size();
        for (const auto& [a, b] : boundary) {
            EXPECT_GE(boundary_at[at(a)], 2)
                << "boundary vertex " << a << " has no twin across the seam";
            if (boundary_at[at(a)] >= 3 && boundary_at[at(b)] < 3)
                lod_seams.beside_junctions.insert(at(b));
            if (boundary_at[at(b)] >= 3 && boundary_at[at(a)] < 3)
                lod_seams.beside_junctions.insert(at(a));
        }
        seams.push_back(std::move(lod_seams));
    }
    return seams;
}

TEST(Attributes, SeamsStayClosedAtEveryLod) {
    // Two charts, split by the plane x = 0.
    const std::vector<LodSeams> seams =
        seams_per_lod([](const Vec3d& c) { return c[0] > 0 ? 1 : 0; });
    ASSERT_FALSE(seams.empty());
    // The seam is decimated too, both sides together (seam pairs, decimation.hpp): without
    // them LOD 0 keeps all of its vertices.
    EXPECT_LT(3 * seams.front().corners, seams.back().corners);
}

TEST(Attributes, SeamsThatMeetStayClosedAndAreDecimatedUpToWhereTheyMeet) {
    // Four charts, the quadrants around the z axis: four seams meet at each pole, where the
    // cut makes four copies of one vertex.
    const std::vector<LodSeams> seams =
        seams_per_lod([](const Vec3d& c) { return (c[0] > 0 ? 1 : 0) + (c[1] > 0 ? 2 : 0); });
    ASSERT_FALSE(seams.empty());
    EXPECT_LT(3 * seams.front().corners, seams.back().corners);
    // The vertices next to a pole on each seam go too (their neighbour there, a copy with
    // three others, has no single partner; a seam pair needs only neighbours that coincide):
    // LOD 0 no longer has all of the full surface's.
    const auto& finest = seams.back().beside_junctions;
    ASSERT_EQ(finest.size(), 8u);  // two poles, four seams each
    std::size_t kept = 0;
    for (const auto& p : finest)
        kept += seams.front().beside_junctions.count(p);
    EXPECT_LT(kept, finest.size());
}

TEST(Attributes, DamagedStreamsGiveAnErrorOrAValidMesh) {
    Mesh mesh = io::synthetic::triangle_sphere(2);
    add_vertex_attributes(mesh);
    add_face_attributes(mesh);
    auto encoded = encode(mesh);
    ASSERT_TRUE(encoded.ok());
    const std::vector<std::uint8_t>& bytes = encoded->bytes;
    for (std::size_t cut = 0; cut < bytes.size(); cut += 7)
        (void)decode(std::span(bytes).first(cut));
    for (std::size_t at = 0; at < bytes.size(); ++at) {
        std::vector<std::uint8_t> damaged = bytes;
        damaged[at] ^= static_cast<std::uint8_t>(1u << (at % 8));
        auto decoded = decode(damaged);
        if (decoded.ok()) {
            EXPECT_TRUE(check_mesh_elements(decoded->mesh).ok()) << "byte " << at;
        }
    }
}

}  // namespace
}  // namespace pmc::codec

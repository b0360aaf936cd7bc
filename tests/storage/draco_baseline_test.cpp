#include "pmc/storage/draco_baseline.hpp"

#include <gtest/gtest.h>

#include "pmc/io/synthetic.hpp"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/geometry_metadata.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace pmc::storage {
namespace {

TEST(DracoBaseline, MeasuresPolygonMeshesByTriangulatingThem) {
    const Mesh quads = io::synthetic::quad_torus(16, 12);
    auto size = draco_compressed_size(quads, 12, k_draco_default_level);
    ASSERT_TRUE(size.ok()) << size.error().message;
    EXPECT_GT(size->bytes, 0u);
    // Far below the raw positions (12 bytes a vertex) and fan triangles.
    EXPECT_LT(size->bytes, quads.vertex_count() * 12);
    EXPECT_GE(size->encode_seconds, 0.0);
    EXPECT_GE(size->decode_seconds, 0.0);
}

TEST(DracoBaseline, FewerBitsGiveFewerBytes) {
    const Mesh sphere = io::synthetic::triangle_sphere(3);
    const auto coarse = draco_compressed_size(sphere, 8);
    const auto fine = draco_compressed_size(sphere, 16);
    ASSERT_TRUE(coarse.ok() && fine.ok());
    EXPECT_LT(coarse->bytes, fine->bytes);
}

TEST(DracoBaseline, RejectsBadArguments) {
    const Mesh mesh = io::synthetic::tetrahedron();
    EXPECT_EQ(draco_compressed_size(mesh, 0).error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(draco_compressed_size(mesh, 12, 11).error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(draco_compressed_size(Mesh{}, 12).error().code, ErrorCode::invalid_argument);
}

// --- With attributes ---------------------------------------------------------------------------

namespace attributes {

constexpr int k_grid = 5;  // vertices per side; (k_grid - 1)^2 quads
constexpr int k_position_bits = 12;
constexpr int k_attribute_bits = 10;
constexpr int k_normal_bits = 8;

std::uint32_t grid_vertex(int x, int y) {
    return static_cast<std::uint32_t>(y * k_grid + x);
}

MeshAttribute attribute(std::string name, AttributeMeaning meaning, AttributeScope scope,
                        ScalarType type, std::uint32_t components) {
    MeshAttribute made;
    made.name = std::move(name);
    made.meaning = meaning;
    made.scope = scope;
    made.type = type;
    made.components = components;
    return made;
}

// A quad grid with one attribute of every kind Draco can hold: vertex colours (uchar), unit
// vertex normals, texture coordinates per corner with a seam down the middle column, a material
// per face (the last row has none), and a float scalar per vertex.
Mesh attributed_grid() {
    Mesh mesh;
    for (int y = 0; y < k_grid; ++y) {
        for (int x = 0; x < k_grid; ++x)
            mesh.positions.push_back({double(x), double(y), 0.1 * double(x * y % 3)});
    }
    MeshAttribute colour =
        attribute("colour", AttributeMeaning::colour, AttributeScope::vertex, ScalarType::u8, 3);
    MeshAttribute normal =
        attribute("normal", AttributeMeaning::normal, AttributeScope::vertex, ScalarType::f32, 3);
    MeshAttribute confidence = attribute("confidence", AttributeMeaning::scalar,
                                         AttributeScope::vertex, ScalarType::f32, 1);
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        colour.values.insert(colour.values.end(),
                             {double(v * 7 % 256), double(v * 13 % 256), double(v * 29 % 256)});
        const Vec3d& p = mesh.positions[v];
        const double n[3] = {p[0] - 2.0, p[1] - 2.0, 3.0};
        const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        normal.values.insert(normal.values.end(), {n[0] / length, n[1] / length, n[2] / length});
        confidence.values.push_back(10.0 * std::sin(double(v)));
    }
    MeshAttribute uv =
        attribute("vt", AttributeMeaning::texcoord, AttributeScope::corner, ScalarType::f32, 2);
    MeshAttribute material =
        attribute("usemtl", AttributeMeaning::label, AttributeScope::face, ScalarType::i32, 1);
    material.labels = {"red", "blue"};
    std::map<std::pair<std::uint32_t, int>, std::uint32_t> uv_rows;  // (vertex, side) -> row
    for (int y = 0; y + 1 < k_grid; ++y) {
        for (int x = 0; x + 1 < k_grid; ++x) {
            const std::uint32_t quad[4] = {grid_vertex(x, y), grid_vertex(x + 1, y),
                                           grid_vertex(x + 1, y + 1), grid_vertex(x, y + 1)};
            mesh.add_face(std::span<const std::uint32_t>(quad, 4));
            const int side = x < k_grid / 2 ? 0 : 1;
            for (const std::uint32_t v : quad) {
                const auto [it, added] = uv_rows.try_emplace({v, side}, uv.rows());
                if (added) {
                    uv.values.push_back(mesh.positions[v][0] / 4.0 + 0.5 * side);
                    uv.values.push_back(mesh.positions[v][1] / 4.0);
                }
                uv.corners.push_back(it->second);
            }
            material.values.push_back(y + 2 == k_grid ? -1.0 : double(y % 2));
        }
    }
    mesh.attributes = {colour, normal, uv, material, confidence};
    mesh.metadata = {{"mtllib", "grid.mtl"}};
    return mesh;
}

DracoAttributeOptions grid_options() {
    DracoAttributeOptions options;
    options.position_bits = k_position_bits;
    options.attribute_bits = k_attribute_bits;
    options.normal_bits = k_normal_bits;
    return options;
}

std::unique_ptr<draco::Mesh> decode_with_draco(const std::vector<char>& bytes) {
    draco::DecoderBuffer buffer;
    buffer.Init(bytes.data(), bytes.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    EXPECT_TRUE(decoded.ok()) << decoded.status().error_msg();
    return decoded.ok() ? std::move(decoded).value() : nullptr;
}

// The decoded attribute whose metadata names it `name`.
const draco::PointAttribute* named(const draco::Mesh& mesh, const std::string& name) {
    for (int id = 0; id < mesh.num_attributes(); ++id) {
        const draco::AttributeMetadata* metadata = mesh.GetAttributeMetadataByAttributeId(id);
        std::string found;
        if (metadata && metadata->GetEntryString("name", &found) && found == name)
            return mesh.attribute(id);
    }
    ADD_FAILURE() << "no Draco attribute named " << name;
    return nullptr;
}

std::vector<double> value_at(const draco::PointAttribute& attribute, draco::PointIndex point) {
    std::vector<double> value(static_cast<std::size_t>(attribute.num_components()));
    EXPECT_TRUE(attribute.ConvertValue<double>(attribute.mapped_index(point),
                                               attribute.num_components(), value.data()));
    return value;
}

// The input vertex nearest a decoded position (the grid's vertices lie 1 apart).
std::uint32_t nearest_vertex(const Mesh& mesh, const std::vector<double>& position) {
    std::uint32_t best = 0;
    double best_distance = 1e30;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        double d = 0;
        for (int axis = 0; axis < 3; ++axis)
            d += (mesh.positions[v][axis] - position[axis]) *
                 (mesh.positions[v][axis] - position[axis]);
        if (d < best_distance) {
            best_distance = d;
            best = v;
        }
    }
    return best;
}

// Half a step of Draco's grid: one range (the widest component's) split into 2^bits - 1 steps.
double half_step(const MeshAttribute& attribute, int bits) {
    double widest = 0;
    for (std::uint32_t c = 0; c < attribute.components; ++c) {
        double low = 1e30, high = -1e30;
        for (std::size_t r = 0; r < attribute.rows(); ++r) {
            low = std::min(low, attribute.row(r)[c]);
            high = std::max(high, attribute.row(r)[c]);
        }
        widest = std::max(widest, high - low);
    }
    return widest / double((1 << bits) - 1) / 2.0 + 1e-6;
}

// Where a decoded corner came from: the input face and its corner (index into face_indices).
struct InputCorner {
    std::size_t face = 0;
    std::size_t corner = 0;
};

InputCorner find_corner(const Mesh& mesh, std::array<std::uint32_t, 3> triangle, int k) {
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        int matched = 0;
        for (const std::uint32_t v : triangle)
            matched += std::count(face.begin(), face.end(), v) > 0 ? 1 : 0;
        if (matched != 3)
            continue;
        const auto at = std::find(face.begin(), face.end(), triangle[k]);
        return {f, mesh.face_offsets[f] + static_cast<std::size_t>(at - face.begin())};
    }
    ADD_FAILURE() << "a decoded triangle is no input face's";
    return {};
}

double angle_between(const std::vector<double>& a, std::span<const double> b) {
    double dot = 0, la = 0, lb = 0;
    for (int k = 0; k < 3; ++k) {
        dot += a[k] * b[k];
        la += a[k] * a[k];
        lb += b[k] * b[k];
    }
    return std::acos(std::clamp(dot / std::sqrt(la * lb), -1.0, 1.0));
}

// Every corner's distinct (vertex, texture row, material): what Draco must keep apart as points.
std::size_t distinct_corner_points(const Mesh& mesh) {
    std::set<std::tuple<std::uint32_t, std::uint32_t, double>> points;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        for (std::size_t c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c)
            points.insert({mesh.face_indices[c], mesh.attributes[2].corners[c],
                           mesh.attributes[3].values[f]});
    }
    return points.size();
}

}  // namespace attributes

TEST(DracoAttributeBaseline, ReportsWhereEachAttributeWent) {
    using namespace attributes;
    const auto result = draco_attribute_size(attributed_grid(), grid_options());
    ASSERT_TRUE(result.ok()) << result.error().message;
    ASSERT_EQ(result->attributes.size(), 5u);
    const std::pair<const char*, int> expected[] = {{"COLOR", 0},
                                                    {"NORMAL", k_normal_bits},
                                                    {"TEX_COORD", k_attribute_bits},
                                                    {"GENERIC", 0},
                                                    {"GENERIC", k_attribute_bits}};
    for (std::size_t k = 0; k < 5; ++k) {
        SCOPED_TRACE(result->attributes[k].name);
        EXPECT_EQ(result->attributes[k].in_baseline, InBaseline::yes);
        EXPECT_EQ(result->attributes[k].draco_type, expected[k].first);
        EXPECT_EQ(result->attributes[k].quantization_bits, expected[k].second);
    }
    EXPECT_EQ(result->size.bytes, result->bytes.size());
}

TEST(DracoAttributeBaseline, BytesDecodeWithEveryAttributeWithinItsQuantization) {
    using namespace attributes;
    const Mesh mesh = attributed_grid();
    const auto result = draco_attribute_size(mesh, grid_options());
    ASSERT_TRUE(result.ok()) << result.error().message;
    const std::unique_ptr<draco::Mesh> decoded = decode_with_draco(result->bytes);
    ASSERT_TRUE(decoded);
    EXPECT_EQ(decoded->num_attributes(), 6);
    EXPECT_EQ(decoded->NumNamedAttributes(draco::GeometryAttribute::GENERIC), 2);
    EXPECT_EQ(decoded->num_faces(), 2 * mesh.face_count());
    // Seams and material borders split vertices, nothing else does.
    EXPECT_EQ(decoded->num_points(), distinct_corner_points(mesh));
    std::string mtllib;
    ASSERT_TRUE(decoded->GetMetadata());
    EXPECT_TRUE(decoded->GetMetadata()->GetEntryString("line_0", &mtllib));
    EXPECT_EQ(mtllib, "mtllib grid.mtl");

    const draco::PointAttribute* position =
        decoded->GetNamedAttribute(draco::GeometryAttribute::POSITION);
    const draco::PointAttribute* colour = named(*decoded, "colour");
    const draco::PointAttribute* normal = named(*decoded, "normal");
    const draco::PointAttribute* uv = named(*decoded, "vt");
    const draco::PointAttribute* material = named(*decoded, "usemtl");
    const draco::PointAttribute* confidence = named(*decoded, "confidence");
    ASSERT_TRUE(colour && normal && uv && material && confidence);
    EXPECT_EQ(colour->data_type(), draco::DT_UINT8);
    EXPECT_EQ(material->data_type(), draco::DT_INT32);
    const double normal_bound = std::sqrt(2.0) * 2.0 / double((1 << k_normal_bits) - 1);
    const double uv_bound = half_step(mesh.attributes[2], k_attribute_bits);
    const double confidence_bound = half_step(mesh.attributes[4], k_attribute_bits);
    for (draco::FaceIndex f(0); f < decoded->num_faces(); ++f) {
        const draco::Mesh::Face& face = decoded->face(f);
        std::array<std::uint32_t, 3> triangle{};
        for (int k = 0; k < 3; ++k)
            triangle[k] = nearest_vertex(mesh, value_at(*position, face[k]));
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = triangle[k];
            const InputCorner input = find_corner(mesh, triangle, k);
            std::array<std::uint8_t, 3> rgb{};
            colour->GetMappedValue(face[k], rgb.data());
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(rgb[c], mesh.attributes[0].row(v)[c]);
            EXPECT_LE(angle_between(value_at(*normal, face[k]), mesh.attributes[1].row(v)),
                      normal_bound);
            const std::vector<double> got_uv = value_at(*uv, face[k]);
            const auto want_uv = mesh.attributes[2].row(mesh.attributes[2].corners[input.corner]);
            EXPECT_NEAR(got_uv[0], want_uv[0], uv_bound);
            EXPECT_NEAR(got_uv[1], want_uv[1], uv_bound);
            EXPECT_EQ(value_at(*material, face[k])[0], mesh.attributes[3].values[input.face]);
            EXPECT_NEAR(value_at(*confidence, face[k])[0], mesh.attributes[4].values[v],
                        confidence_bound);
        }
    }
}

TEST(DracoAttributeBaseline, ExactFloatsComeBackBitForBit) {
    using namespace attributes;
    const Mesh mesh = attributed_grid();
    DracoAttributeOptions options = grid_options();
    options.floats = FloatAttributes::exact;
    const auto result = draco_attribute_size(mesh, options);
    ASSERT_TRUE(result.ok()) << result.error().message;
    for (const DracoAttributeUse& use : result->attributes)
        EXPECT_EQ(use.quantization_bits, 0) << use.name;
    const std::unique_ptr<draco::Mesh> decoded = decode_with_draco(result->bytes);
    ASSERT_TRUE(decoded);
    const draco::PointAttribute* position =
        decoded->GetNamedAttribute(draco::GeometryAttribute::POSITION);
    const draco::PointAttribute* confidence = named(*decoded, "confidence");
    ASSERT_TRUE(confidence);
    for (draco::PointIndex p(0); p < decoded->num_points(); ++p) {
        const std::uint32_t v = nearest_vertex(mesh, value_at(*position, p));
        float got = 0;
        confidence->GetMappedValue(p, &got);
        EXPECT_EQ(got, static_cast<float>(mesh.attributes[4].values[v]));
    }
}

TEST(DracoAttributeBaseline, FewerAttributeBitsGiveFewerBytes) {
    using namespace attributes;
    const Mesh mesh = attributed_grid();
    DracoAttributeOptions coarse = grid_options();
    coarse.attribute_bits = 6;
    DracoAttributeOptions fine = grid_options();
    fine.attribute_bits = 16;
    const auto coarse_size = draco_attribute_size(mesh, coarse);
    const auto fine_size = draco_attribute_size(mesh, fine);
    ASSERT_TRUE(coarse_size.ok() && fine_size.ok());
    EXPECT_LT(coarse_size->size.bytes, fine_size->size.bytes);
    // And attributes cost bytes: the same mesh without them is smaller still.
    Mesh bare = mesh;
    bare.attributes.clear();
    const auto bare_size = draco_attribute_size(bare, coarse);
    ASSERT_TRUE(bare_size.ok());
    EXPECT_LT(bare_size->size.bytes, coarse_size->size.bytes);
}

TEST(DracoAttributeBaseline, AttributeDracoCannotHoldIsReportedNotDropped) {
    using namespace attributes;
    Mesh mesh = attributed_grid();
    MeshAttribute wide = attribute("spectrum", AttributeMeaning::scalar, AttributeScope::vertex,
                                   ScalarType::f32, 200);
    wide.values.assign(mesh.vertex_count() * 200, 0.5);
    mesh.attributes.push_back(wide);
    const auto result = draco_attribute_size(mesh, grid_options());
    ASSERT_TRUE(result.ok()) << result.error().message;
    ASSERT_EQ(result->attributes.size(), 6u);
    EXPECT_EQ(result->attributes[5].in_baseline, InBaseline::no);
    EXPECT_NE(result->attributes[5].reason.find("200 components"), std::string::npos);
    const std::unique_ptr<draco::Mesh> decoded = decode_with_draco(result->bytes);
    ASSERT_TRUE(decoded);
    EXPECT_EQ(decoded->num_attributes(), 6);
}

TEST(DracoAttributeBaseline, RejectsRowsThatDoNotFitTheirScope) {
    using namespace attributes;
    Mesh mesh = attributed_grid();
    mesh.attributes[4].values.pop_back();  // one vertex short
    const auto short_rows = draco_attribute_size(mesh, grid_options());
    ASSERT_FALSE(short_rows.ok());
    EXPECT_EQ(short_rows.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(short_rows.error().message.find("'confidence'"), std::string::npos);
    EXPECT_NE(short_rows.error().message.find("24 rows for 25 vertices"), std::string::npos);

    mesh = attributed_grid();
    mesh.attributes[2].corners[3] = 1000;
    const auto bad_corner = draco_attribute_size(mesh, grid_options());
    ASSERT_FALSE(bad_corner.ok());
    EXPECT_NE(bad_corner.error().message.find("corner 3 names row 1000"), std::string::npos);

    DracoAttributeOptions options = grid_options();
    options.normal_bits = 0;
    EXPECT_EQ(draco_attribute_size(attributed_grid(), options).error().code,
              ErrorCode::invalid_argument);
}

}  // namespace
}  // namespace pmc::storage

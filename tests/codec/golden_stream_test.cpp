// Golden streams pin the format: meshes built here with integer arithmetic only (so every
// platform builds the same doubles) must encode to exactly the stored bytes, and the stored
// bytes must decode to those meshes. A format change fails here until the golden files are
// regenerated on purpose: PMC_UPDATE_GOLDEN=1 pmc_codec_tests --gtest_filter='GoldenStream*'.
// A change that older streams would decode differently bumps the format version, keeps the
// older stable versions decoding, and records the new one (stable_format_test.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "mesh_compare.hpp"
#include "pmc/codec/codec.hpp"

namespace pmc::codec {
namespace {

const std::filesystem::path k_golden_dir =
    std::filesystem::path(PMC_SOURCE_DIR) / "tests/codec/golden";

std::uint32_t hash(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

// An n x n grid of quads over a bumpy height field, half of the cells split into triangles:
// mixed degrees and a boundary.
Mesh golden_terrain(int n) {
    Mesh m;
    for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
            const double h =
                static_cast<double>(hash(static_cast<std::uint32_t>(i * 977 + j)) % 64) / 16.0;
            m.positions.push_back({static_cast<double>(i), static_cast<double>(j), h});
        }
    }
    auto id = [n](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            if ((i + j) % 3 == 0) {
                m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
                m.add_face({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
            } else {
                m.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
            }
        }
    }
    return m;
}

// A closed box of n x n quads per side with integer coordinates and bumps.
Mesh golden_box(int n) {
    Mesh box;
    // Six faces of a cube: reuse a per-face grid and weld through a coordinate map.
    std::vector<std::uint32_t> index((n + 1) * (n + 1) * (n + 1), UINT32_MAX);
    auto vertex = [&](int x, int y, int z) {
        const std::size_t key = (static_cast<std::size_t>(x) * (n + 1) + y) * (n + 1) + z;
        if (index[key] == UINT32_MAX) {
            index[key] = static_cast<std::uint32_t>(box.positions.size());
            const double bump =
                static_cast<double>(hash(static_cast<std::uint32_t>(key)) % 8) / 32.0;
            box.positions.push_back({x + bump, y - bump, z + bump});
        }
        return index[key];
    };
    for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
            box.add_face({vertex(a, b, 0), vertex(a, b + 1, 0), vertex(a + 1, b + 1, 0),
                          vertex(a + 1, b, 0)});
            box.add_face({vertex(a, b, n), vertex(a + 1, b, n), vertex(a + 1, b + 1, n),
                          vertex(a, b + 1, n)});
            box.add_face({vertex(a, 0, b), vertex(a + 1, 0, b), vertex(a + 1, 0, b + 1),
                          vertex(a, 0, b + 1)});
            box.add_face({vertex(a, n, b), vertex(a, n, b + 1), vertex(a + 1, n, b + 1),
                          vertex(a + 1, n, b)});
            box.add_face({vertex(0, a, b), vertex(0, a, b + 1), vertex(0, a + 1, b + 1),
                          vertex(0, a + 1, b)});
            box.add_face({vertex(n, a, b), vertex(n, a + 1, b), vertex(n, a + 1, b + 1),
                          vertex(n, a, b + 1)});
        }
    }
    return box;
}

// golden_box with every defect the restore LOD carries (format.hpp): a fin on an edge (three
// faces), a tetrahedron touching a corner (a bow-tie vertex), a flipped face, a repeated face,
// faces of 2 vertices and with a vertex twice, a line and a point.
Mesh golden_odd_box(int n) {
    Mesh mesh = golden_box(n);
    auto add = [&](double x, double y, double z) {
        mesh.positions.push_back({x, y, z});
        return static_cast<std::uint32_t>(mesh.positions.size() - 1);
    };
    const std::vector<std::uint32_t> first(mesh.face(0).begin(), mesh.face(0).end());
    const std::uint32_t tip = add(-3, -3, -3);
    mesh.add_face({first[0], first[1], tip});
    const std::uint32_t a = add(-1, -2, -1), b = add(-2, -1, -1), c = add(-1, -1, -2);
    mesh.add_face({tip, a, b});
    mesh.add_face({tip, b, c});
    mesh.add_face({tip, c, a});
    mesh.add_face({a, c, b});
    std::reverse(mesh.face_indices.begin() + mesh.face_offsets[3],
                 mesh.face_indices.begin() + mesh.face_offsets[4]);
    const std::vector<std::uint32_t> repeated(mesh.face(7).begin(), mesh.face(7).end());
    mesh.add_face(repeated);
    mesh.add_face({first[2], first[3]});
    mesh.add_face({first[0], first[2], first[0], tip});
    mesh.add_line(std::vector<std::uint32_t>{tip, a, first[1]});
    mesh.point_indices = {add(7, 7, 7), b};
    return mesh;
}

// golden_box with attributes of each kind (format.hpp, version 7): vertex colours, a float
// vertex property, texture coordinates per corner (each side its own chart: seams on the box's
// edges), a label per side, and metadata lines.
Mesh golden_attributed_box(int n) {
    Mesh mesh = golden_box(n);
    MeshAttribute colour;
    colour.name = "colour";
    colour.meaning = AttributeMeaning::colour;
    colour.type = ScalarType::u8;
    colour.components = 3;
    MeshAttribute height;
    height.name = "height";
    height.components = 1;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        for (int c = 0; c < 3; ++c)
            colour.values.push_back(
                std::fmod(std::floor(std::fabs(mesh.positions[v][c]) * 40), 256));
        height.values.push_back(static_cast<float>(mesh.positions[v][2] / n));
    }
    MeshAttribute uv;
    uv.name = "vt";
    uv.meaning = AttributeMeaning::texcoord;
    uv.scope = AttributeScope::corner;
    uv.components = 2;
    MeshAttribute side;
    side.name = "usemtl";
    side.meaning = AttributeMeaning::label;
    side.scope = AttributeScope::face;
    side.type = ScalarType::i32;
    side.labels = {"z0", "zn", "y0", "yn", "x0", "xn"};
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const int s = static_cast<int>(f % 6);  // golden_box adds the six sides in turn
        side.values.push_back(s);
        const int axis = 2 - s / 2;  // the axis the side is flat in
        for (const std::uint32_t v : mesh.face(f)) {
            uv.corners.push_back(static_cast<std::uint32_t>(uv.rows()));
            uv.values.push_back(static_cast<float>(mesh.positions[v][(axis + 1) % 3] / n));
            uv.values.push_back(static_cast<float>(mesh.positions[v][(axis + 2) % 3] / n + s));
        }
    }
    mesh.attributes = {colour, height, uv, side};
    mesh.metadata = {{"mtllib", "box.mtl"}, {"comment", "golden"}};
    return mesh;
}

struct GoldenCase {
    const char* file;
    Mesh mesh;
    EncodeOptions options;
};

std::vector<GoldenCase> golden_cases() {
    EncodeOptions ten;
    ten.bits = 10;
    EncodeOptions all;
    all.adaptive_quantization = false;
    EncodeOptions exact;
    exact.exact_positions = true;
    EncodeOptions plain;
    plain.connectivity_prediction = plain.curvature_prediction = plain.lifting = false;
    return {{"terrain-12.pmc", golden_terrain(16), all},
            {"box-10.pmc", golden_box(6), ten},
            {"box-plain-12.pmc", golden_box(5), plain},
            {"odd-box-12.pmc", golden_odd_box(5), {}},
            {"terrain-exact-12.pmc", golden_terrain(8), exact},
            {"box-attributes-12.pmc", golden_attributed_box(4), {}},
            // Large enough for the coarse steps that remove chord vertices (format 13).
            {"terrain-64-12.pmc", golden_terrain(64), {}}};
}

std::vector<std::uint8_t> read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(GoldenStream, EncoderReproducesAndDecoderReadsTheGoldenBytes) {
    const bool update = std::getenv("PMC_UPDATE_GOLDEN") != nullptr;
    std::uint64_t chord_vertices = 0;
    for (const GoldenCase& c : golden_cases()) {
        SCOPED_TRACE(c.file);
        auto encoded = encode(c.mesh, c.options);
        ASSERT_TRUE(encoded.ok()) << encoded.error().message;
        chord_vertices += encoded->stats.chord_vertices;
        const auto path = k_golden_dir / c.file;
        if (update) {
            std::ofstream out(path, std::ios::binary);
            out.write(reinterpret_cast<const char*>(encoded->bytes.data()),
                      static_cast<std::streamsize>(encoded->bytes.size()));
        }
        const std::vector<std::uint8_t> golden = read_file(path);
        ASSERT_FALSE(golden.empty()) << "missing golden file " << path;
        EXPECT_EQ(encoded->bytes, golden) << "the stream format changed";
        auto decoded = decode(golden);
        ASSERT_TRUE(decoded.ok()) << decoded.error().message;
        EXPECT_TRUE(decoded->complete);
        EXPECT_TRUE(test::same_mesh_exactly(c.mesh, decoded->mesh, encoded->vertex_order,
                                            decoded->info.step));
        EXPECT_EQ(decoded->mesh.attributes.size(), c.mesh.attributes.size());
        EXPECT_EQ(decoded->mesh.metadata, c.mesh.metadata);
    }
    EXPECT_GT(chord_vertices, 0u) << "no golden stream pins the chord symbols (format 13)";
}

}  // namespace
}  // namespace pmc::codec

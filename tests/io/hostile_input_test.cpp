// Readers on hostile bytes: every prefix of a valid file and thousands of deterministic random
// mutations must end in a clean error or a mesh that obeys the element rules (well-formed
// offsets, every face, line and point index in range, lines of two or more vertices, finite
// coordinates; faces of any degree and repeats are allowed), never a crash, a hang or a
// sanitizer report. Each input gets its own exact-size allocation so overreads are caught.

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "pmc/io/mesh_file.hpp"

namespace pmc::io {
namespace {

struct Sample {
    const char* name;
    MeshFormat format;
    std::string bytes;
};

// The awkward mesh with what no manifold carries: degenerate faces, lines and points.
Mesh mesh_with_everything() {
    Mesh mesh = test::awkward_mesh();
    mesh.add_face({0, 1});
    mesh.add_face({2, 2, 3});
    mesh.add_face(std::span<const std::uint32_t>{});
    const std::uint32_t line[] = {4, 5, 6};
    mesh.add_line(line);
    mesh.point_indices = {7, 16};
    return mesh;
}

std::vector<Sample> samples() {
    const Mesh mesh = mesh_with_everything();
    WriteOptions ascii;
    ascii.ply_encoding = PlyEncoding::ascii;
    WriteOptions big;
    big.ply_encoding = PlyEncoding::binary_big_endian;
    return {
        {"m.off", MeshFormat::off, format_mesh(mesh, MeshFormat::off)},
        {"m.obj", MeshFormat::obj, format_mesh(mesh, MeshFormat::obj)},
        {"m.ply", MeshFormat::ply, format_mesh(mesh, MeshFormat::ply, ascii)},
        {"m.ply", MeshFormat::ply, format_mesh(mesh, MeshFormat::ply)},
        {"m.ply", MeshFormat::ply, format_mesh(mesh, MeshFormat::ply, big)},
        {"m.obj", MeshFormat::obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 -1/1\n"},
        {"m.obj", MeshFormat::obj, "v 0 0 \\\r\n0\rv 1 0 0 # c\nv 0 1 0\nl 1/1 2 \\\n3\np -1\n"},
    };
}

// Offsets that start at 0, never decrease and end at the index count.
::testing::AssertionResult well_formed(const std::vector<std::uint32_t>& offsets,
                                       std::size_t indices, std::uint32_t min_length) {
    if (offsets.empty() || offsets.front() != 0 || offsets.back() != indices)
        return ::testing::AssertionFailure() << "offsets do not span the indices";
    for (std::size_t i = 1; i < offsets.size(); ++i) {
        if (offsets[i] < offsets[i - 1] + min_length)
            return ::testing::AssertionFailure() << "element " << i - 1 << " is too short";
    }
    return ::testing::AssertionSuccess();
}

::testing::AssertionResult obeys_element_rules(const Mesh& mesh) {
    if (auto faces = well_formed(mesh.face_offsets, mesh.face_indices.size(), 0); !faces)
        return faces << " (faces)";
    if (auto lines = well_formed(mesh.line_offsets, mesh.line_indices.size(), 2); !lines)
        return lines << " (lines)";
    for (const auto* indices : {&mesh.face_indices, &mesh.line_indices, &mesh.point_indices}) {
        for (const std::uint32_t v : *indices) {
            if (v >= mesh.vertex_count())
                return ::testing::AssertionFailure() << "index " << v << " out of range";
        }
    }
    for (const Vec3d& p : mesh.positions) {
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            return ::testing::AssertionFailure() << "a coordinate is not finite";
    }
    return ::testing::AssertionSuccess();
}

// Parses a private copy of exactly `bytes.size()` bytes; checks what the reader promises.
void check_parse(const Sample& sample, std::string_view bytes) {
    const std::unique_ptr<char[]> copy(new char[bytes.size() + (bytes.empty() ? 1 : 0)]);
    std::memcpy(copy.get(), bytes.data(), bytes.size());
    const Result<Mesh> mesh =
        parse_mesh(std::string_view(copy.get(), bytes.size()), sample.format, sample.name);
    if (!mesh.ok()) {
        EXPECT_NE(mesh.error().message.find(sample.name), std::string::npos)
            << mesh.error().message;
        return;
    }
    EXPECT_TRUE(obeys_element_rules(*mesh));
}

TEST(HostileInput, EveryPrefixFailsCleanlyOrParses) {
    for (const Sample& sample : samples()) {
        for (std::size_t size = 0; size <= sample.bytes.size(); ++size) {
            check_parse(sample, std::string_view(sample.bytes).substr(0, size));
        }
    }
}

TEST(HostileInput, RandomMutationsFailCleanlyOrParse) {
    std::mt19937 random(20240611);  // fixed: the same inputs on every run
    const char k_interesting[] = {'\0', '\n', '\r', ' ', '-', '+', '.',    '/',
                                  '#',  'e',  'n',  '9', '0', '1', '\xff', '\x7f'};
    for (const Sample& sample : samples()) {
        for (int round = 0; round < 1500; ++round) {
            std::string bytes = sample.bytes;
            const int edits = 1 + static_cast<int>(random() % 4);
            for (int e = 0; e < edits && !bytes.empty(); ++e) {
                const std::size_t at = random() % bytes.size();
                switch (random() % 4) {
                    case 0:
                        bytes[at] = static_cast<char>(random() % 256);
                        break;
                    case 1:
                        bytes[at] = k_interesting[random() % sizeof k_interesting];
                        break;
                    case 2:
                        bytes.erase(at, 1 + random() % 8);
                        break;
                    default:
                        bytes.insert(at, 1, k_interesting[random() % sizeof k_interesting]);
                }
            }
            check_parse(sample, bytes);
        }
    }
}

}  // namespace
}  // namespace pmc::io

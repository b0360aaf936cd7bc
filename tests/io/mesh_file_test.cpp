// Writers and the file facade: exact write/read round trips in every format and PLY encoding,
// format detection, and atomic writes that leave nothing behind on failure.

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "pmc/io/mesh_file.hpp"
#include "temp_dir.hpp"

namespace pmc::io {
namespace {

namespace fs = std::filesystem;
using test::fails_with;
using test::same_mesh_bits;

struct Encoding {
    MeshFormat format;
    PlyEncoding ply;
    const char* name;
};

const Encoding k_encodings[] = {
    {MeshFormat::off, PlyEncoding::ascii, "off"},
    {MeshFormat::obj, PlyEncoding::ascii, "obj"},
    {MeshFormat::ply, PlyEncoding::ascii, "ply_ascii"},
    {MeshFormat::ply, PlyEncoding::binary_little_endian, "ply_binary_little_endian"},
    {MeshFormat::ply, PlyEncoding::binary_big_endian, "ply_binary_big_endian"},
};

Result<Mesh> round_trip(const Mesh& mesh, const Encoding& encoding) {
    WriteOptions options;
    options.ply_encoding = encoding.ply;
    const std::string bytes = format_mesh(mesh, encoding.format, options);
    return parse_mesh(bytes, encoding.format, encoding.name);
}

// A single 300-gon over 70000 vertices: list counts beyond uchar, indices beyond ushort.
Mesh big_polygon_mesh() {
    Mesh mesh;
    for (int v = 0; v < 70000; ++v) {
        mesh.positions.push_back({v * 0.001, -v / 7.0, 1e-10 * v});
    }
    std::vector<std::uint32_t> face;
    for (std::uint32_t i = 0; i < 300; ++i)
        face.push_back(69999 - i * 200);
    mesh.add_face(face);
    mesh.add_face({0, 1, 2});
    return mesh;
}

class RoundTrip : public ::testing::TestWithParam<Encoding> {};

INSTANTIATE_TEST_SUITE_P(AllEncodings, RoundTrip, ::testing::ValuesIn(k_encodings),
                         [](const ::testing::TestParamInfo<Encoding>& param_info) {
                             return std::string(param_info.param.name);
                         });

TEST_P(RoundTrip, AwkwardDoublesComeBackBitForBit) {
    const Mesh mesh = test::awkward_mesh();
    const Result<Mesh> back = round_trip(mesh, GetParam());
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_TRUE(same_mesh_bits(mesh, *back));
}

TEST_P(RoundTrip, LargeDegreesAndIndicesComeBackExactly) {
    const Mesh mesh = big_polygon_mesh();
    const Result<Mesh> back = round_trip(mesh, GetParam());
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_TRUE(same_mesh_bits(mesh, *back));
}

// Faces no manifold carries: of degree 0, 1 and 2, and repeating a vertex.
Mesh degenerate_faces_mesh() {
    Mesh mesh;
    for (int v = 0; v < 5; ++v)
        mesh.positions.push_back({v * 0.5, v * 0.25, -v * 1.0});
    mesh.add_face({0, 1, 2});
    mesh.add_face({3, 4});
    mesh.add_face({2});
    mesh.add_face(std::span<const std::uint32_t>{});
    mesh.add_face({0, 1, 0, 3});
    mesh.add_face({4, 4, 4});
    return mesh;
}

TEST_P(RoundTrip, FacesOfAnyDegreeAndRepeatedVerticesComeBackAsWritten) {
    const Mesh mesh = degenerate_faces_mesh();
    EXPECT_TRUE(not_written(mesh, GetParam().format).empty());
    const Result<Mesh> back = round_trip(mesh, GetParam());
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_TRUE(same_mesh_bits(mesh, *back));
}

TEST_P(RoundTrip, LinesAndPointsComeBackOrAreNamedAsNotWritten) {
    Mesh mesh = degenerate_faces_mesh();
    const std::uint32_t segment[] = {1, 3};
    const std::uint32_t polyline[] = {0, 1, 2, 4};
    mesh.add_line(segment);
    mesh.add_line(polyline);
    mesh.point_indices = {4, 2};
    const Result<Mesh> back = round_trip(mesh, GetParam());
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_TRUE(same_mesh_bits(mesh, *back));  // faces and positions, whatever the format
    const NotKept lost = not_written(mesh, GetParam().format);
    switch (GetParam().format) {
        case MeshFormat::obj:
            EXPECT_TRUE(lost.empty());
            EXPECT_EQ(back->line_offsets, mesh.line_offsets);
            EXPECT_EQ(back->line_indices, mesh.line_indices);
            EXPECT_EQ(back->point_indices, mesh.point_indices);
            break;
        case MeshFormat::ply:
            // Segments: the polyline of 4 vertices comes back as its 3 segments.
            EXPECT_EQ(back->line_indices, (std::vector<std::uint32_t>{1, 3, 0, 1, 1, 2, 2, 4}));
            EXPECT_EQ(back->line_count(), 4u);
            EXPECT_TRUE(back->point_indices.empty());
            EXPECT_EQ(lost, (NotKept{"PLY edges hold only segments (1 polyline of more than 2 "
                                     "vertices written as 4 segments)",
                                     "PLY cannot hold points (2 points dropped)"}));
            break;
        case MeshFormat::off:
            EXPECT_EQ(back->line_count(), 0u);
            EXPECT_TRUE(back->point_indices.empty());
            EXPECT_EQ(lost, (NotKept{"OFF cannot hold lines (2 lines dropped)",
                                     "OFF cannot hold points (2 points dropped)"}));
            break;
    }
}

TEST(MeshFileWriter, PlyWithoutLinesHasNoEdgeElement) {
    EXPECT_EQ(format_mesh(degenerate_faces_mesh(), MeshFormat::ply).find("element edge"),
              std::string::npos);
}

TEST_P(RoundTrip, FloatOnlyCoordinatesComeBackExactly) {
    Mesh mesh;
    for (int v = 0; v < 5; ++v) {
        mesh.positions.push_back({static_cast<double>(0.1f * static_cast<float>(v)), -0.0,
                                  static_cast<double>(3.4e38f)});
    }
    mesh.add_face({0, 1, 2, 3, 4});
    const Result<Mesh> back = round_trip(mesh, GetParam());
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_TRUE(same_mesh_bits(mesh, *back));
}

TEST_P(RoundTrip, EmptyMeshAndUnusedVertices) {
    const Mesh empty;
    const Result<Mesh> empty_back = round_trip(empty, GetParam());
    ASSERT_TRUE(empty_back.ok()) << empty_back.error().message;
    EXPECT_TRUE(same_mesh_bits(empty, *empty_back));
    Mesh points;
    points.positions = {{1, 2, 3}, {4, 5, 6}};
    const Result<Mesh> points_back = round_trip(points, GetParam());
    ASSERT_TRUE(points_back.ok()) << points_back.error().message;
    EXPECT_TRUE(same_mesh_bits(points, *points_back));
}

TEST(PlyWriter, BinaryUsesFloatsWhenTheyAreExactAndDoublesOtherwise) {
    Mesh exact;
    exact.positions = {{0.5, 0.25, -2.0}, {1, 0, 0}, {0, 1, 0}};
    exact.add_face({0, 1, 2});
    const std::string small = format_mesh(exact, MeshFormat::ply);
    EXPECT_NE(small.find("format binary_little_endian 1.0"), std::string::npos);
    EXPECT_NE(small.find("property float x"), std::string::npos);
    EXPECT_NE(small.find("property list uchar uchar vertex_indices"), std::string::npos);
    Mesh inexact = exact;
    inexact.positions[1][0] = 0.1;
    EXPECT_NE(format_mesh(inexact, MeshFormat::ply).find("property double x"), std::string::npos);
}

TEST(MeshFormat, ComesFromTheExtensionCaseInsensitively) {
    EXPECT_EQ(*format_from_path("a/b.OFF"), MeshFormat::off);
    EXPECT_EQ(*format_from_path("x.Obj"), MeshFormat::obj);
    EXPECT_EQ(*format_from_path("x.ply"), MeshFormat::ply);
    EXPECT_TRUE(fails_with(format_from_path("x.stl"), ErrorCode::invalid_argument, {"x.stl"}));
    EXPECT_TRUE(fails_with(format_from_path("noext"), ErrorCode::invalid_argument, {"noext"}));
    EXPECT_STREQ(format_name(MeshFormat::ply), "ply");
}

class MeshFileTest : public test::TempDirTest {
  protected:
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(temp_path())) {
            names.push_back(entry.path().filename().string());
        }
        std::sort(names.begin(), names.end());
        return names;
    }
};

TEST_F(MeshFileTest, WritesAndReadsBackEveryFormat) {
    const Mesh mesh = test::awkward_mesh();
    for (const char* file : {"m.off", "m.obj", "m.ply"}) {
        const fs::path path = temp_path() / file;
        const Status written = write_mesh_file(mesh, path);
        ASSERT_TRUE(written.ok()) << written.error().message;
        const Result<Mesh> back = read_mesh_file(path);
        ASSERT_TRUE(back.ok()) << back.error().message;
        EXPECT_TRUE(same_mesh_bits(mesh, *back)) << file;
    }
    // No temporary files are left beside the targets.
    EXPECT_EQ(entries(), (std::vector<std::string>{"m.obj", "m.off", "m.ply"}));
}

TEST_F(MeshFileTest, OverwritesAnExistingFile) {
    const fs::path path = temp_dir().write_file("m.obj", "old contents");
    ASSERT_TRUE(write_mesh_file(test::awkward_mesh(), path).ok());
    EXPECT_TRUE(read_mesh_file(path).ok());
    EXPECT_EQ(entries(), (std::vector<std::string>{"m.obj"}));
}

TEST_F(MeshFileTest, AFailedWriteLeavesNothingBehind) {
    // The target is a directory: the temporary file is written, the rename fails.
    fs::create_directory(temp_path() / "target.off");
    fs::create_directory(temp_path() / "target.off" / "inside");
    const Status over_directory = write_mesh_file(test::awkward_mesh(), temp_path() / "target.off");
    EXPECT_TRUE(fails_with(over_directory, ErrorCode::io_error, {"target.off"}));
    EXPECT_EQ(entries(), (std::vector<std::string>{"target.off"}));
    // The directory does not exist: nothing can be created.
    const Status missing_dir = write_mesh_file(test::awkward_mesh(), temp_path() / "no" / "m.off");
    EXPECT_TRUE(fails_with(missing_dir, ErrorCode::not_found, {"m.off"}));
    EXPECT_EQ(entries(), (std::vector<std::string>{"target.off"}));
    // An unknown extension writes nothing at all.
    EXPECT_TRUE(fails_with(write_mesh_file(test::awkward_mesh(), temp_path() / "m.stl"),
                           ErrorCode::invalid_argument, {"m.stl"}));
    EXPECT_EQ(entries(), (std::vector<std::string>{"target.off"}));
}

TEST_F(MeshFileTest, ReadErrorsNameThePath) {
    const fs::path missing = temp_path() / "missing.ply";
    EXPECT_TRUE(fails_with(read_mesh_file(missing), ErrorCode::not_found, {missing.string()}));
    fs::create_directory(temp_path() / "dir.obj");
    EXPECT_TRUE(
        fails_with(read_mesh_file(temp_path() / "dir.obj"), ErrorCode::io_error, {"dir.obj"}));
    const fs::path garbage = temp_dir().write_file("garbage.ply", "ply\nformat ascii 1.0\nnope\n");
    EXPECT_TRUE(
        fails_with(read_mesh_file(garbage), ErrorCode::parse_error, {garbage.string(), "line 3"}));
}

}  // namespace
}  // namespace pmc::io

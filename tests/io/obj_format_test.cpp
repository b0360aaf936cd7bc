// OBJ reading: corner forms, relative indices, ignored statements, and the strictness rules
// with the file and line named.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "pmc/io/mesh_file.hpp"

namespace pmc::io {
namespace {

using test::fails_with;

Result<Mesh> parse_obj(const std::string& text) {
    return parse_mesh(text, MeshFormat::obj, "bad.obj");
}

std::vector<std::uint32_t> face_of(const Mesh& mesh, std::size_t f) {
    return {mesh.face(f).begin(), mesh.face(f).end()};
}

constexpr const char* k_square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

TEST(ObjReader, ReadsEveryCornerForm) {
    const Result<Mesh> mesh = parse_obj(std::string(k_square) +
                                        "vt 0 0\nvt 1 0\nvn 0 0 1\n"
                                        "f 1 2 3\n"
                                        "f 1/1 2/2 3/1\n"
                                        "f 1//1 2//1 4//1\n"
                                        "f 1/1/1 3/2/1 4/1/1\n"
                                        "f 1/ 2/ 4/\n");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->face_count(), 5u);
    EXPECT_EQ(face_of(*mesh, 0), (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(face_of(*mesh, 1), (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(face_of(*mesh, 2), (std::vector<std::uint32_t>{0, 1, 3}));
    EXPECT_EQ(face_of(*mesh, 3), (std::vector<std::uint32_t>{0, 2, 3}));
    EXPECT_EQ(face_of(*mesh, 4), (std::vector<std::uint32_t>{0, 1, 3}));
}

TEST(ObjReader, NegativeIndicesAreRelativeToTheVerticesSoFar) {
    const Result<Mesh> mesh =
        parse_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nf -3 -2 -1\nv 0 1 0\nf -4 -2 -1\n");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(face_of(*mesh, 0), (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(face_of(*mesh, 1), (std::vector<std::uint32_t>{0, 2, 3}));
}

TEST(ObjReader, IgnoresGroupsMaterialsCommentsAndAcceptsCrlf) {
    const Result<Mesh> mesh = parse_obj(
        "# header\r\nmtllib a.mtl\r\no thing\r\ng group\r\ns 1\r\nusemtl red\r\n"
        "v\t0 0 0\r\nv 1 0 0 1.0\r\nv 1 1 0 0.5 0.5 0.5\r\nv 0 1 0\r\n"
        "f\t1\t2\t3\t4 # a quad\r\n\r\n");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->vertex_count(), 4u);
    ASSERT_EQ(mesh->face_count(), 1u);
    EXPECT_EQ(mesh->face_degree(0), 4u);
}

TEST(ObjReader, AcceptsFacesThatNameLaterVertices) {
    const Result<Mesh> mesh = parse_obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->face_count(), 1u);
}

TEST(ObjReader, IndexZeroIsAnError) {
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2 3\nf 0 1 2\n"),
                           ErrorCode::invalid_mesh,
                           {"bad.obj", "line 6", "face 1", "index 0", "start at 1"}));
}

TEST(ObjReader, IndexOutOfRange) {
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2 5\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "face 0", "index 5 is out of range"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2 -5\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "-5"}));
    // A forward reference that the rest of the file never satisfies.
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 0\nf 1 2 3\nv 1 0 0\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 2", "face 0", "index 3"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2 99999999999999999999\n"),
                           ErrorCode::invalid_mesh, {"bad.obj", "line 5", "out of range"}));
}

TEST(ObjReader, FaceWithFewerThanThreeVertices) {
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "face 0", "2 vertices"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "0 vertices"}));
}

TEST(ObjReader, FaceRepeatingAVertexQuotesTheFilesNumbering) {
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2 3 2\n"),
                           ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "face 0", "vertex 2 twice"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 4 -1\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "vertex 4 twice"}));
}

TEST(ObjReader, NanAndInfiniteCoordinates) {
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 0\nv 0 NaN 0\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 2", "vertex 1", "NaN"}));
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 inf\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 1", "vertex 0", "infinite"}));
}

TEST(ObjReader, HomogeneousWOtherThanOneIsRefused) {
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 0 2\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 1", "w must be 1"}));
}

TEST(ObjReader, TruncatedBody) {
    // OBJ has no counts, so only a cut that leaves an incomplete element is detectable: here
    // the last line is cut inside a vertex, then inside a face.
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 0\nv 1 0"), ErrorCode::parse_error,
                           {"bad.obj", "line 2", "vertex 1", "coordinate z"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "face 0", "2 vertices"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2 3 4/-"), ErrorCode::parse_error,
                           {"bad.obj", "line 5", "'-'"}));
}

TEST(ObjReader, GarbageTokens) {
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 0\nv 1 0 zero\n"), ErrorCode::parse_error,
                           {"bad.obj", "line 2", "'zero'"}));
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 0 1 2\n"), ErrorCode::parse_error,
                           {"bad.obj", "line 1", "vertex 0"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2 x3\n"), ErrorCode::parse_error,
                           {"bad.obj", "line 5", "'x3'"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2 3/a\n"), ErrorCode::parse_error,
                           {"bad.obj", "line 5", "'a'"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "f 1 2 3/1/1/1\n"),
                           ErrorCode::parse_error, {"bad.obj", "line 5", "three parts"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "frobnicate 1 2\n"),
                           ErrorCode::parse_error, {"bad.obj", "line 5", "'frobnicate'"}));
}

TEST(ObjReader, GeometryPmcCannotStoreIsRefusedNotDropped) {
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "l 1 2\n"), ErrorCode::parse_error,
                           {"bad.obj", "line 5", "'l'"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "p 1\n"), ErrorCode::parse_error,
                           {"bad.obj", "line 5", "'p'"}));
}

}  // namespace
}  // namespace pmc::io

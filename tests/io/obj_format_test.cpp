// OBJ reading: corner forms, relative indices, faces of any degree, points and polylines, what
// is reported as not kept, files as common tools write them (continued lines, CR line ends, a
// byte-order mark), and the rules against garbage with the file and line named.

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

TEST(ObjReader, KeepsFacesOfAnyDegreeAndRepeatedVertices) {
    // A demanding archive keeps what the file says: two-vertex, one-vertex and empty faces,
    // and faces that name a vertex twice (relative indices included), in file order.
    const Result<Mesh> mesh =
        parse_obj(std::string(k_square) + "f 1 2\nf 3\nf\nf 1 2 3 2\nf 1 4 -1\n");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->face_count(), 5u);
    EXPECT_EQ(face_of(*mesh, 0), (std::vector<std::uint32_t>{0, 1}));
    EXPECT_EQ(face_of(*mesh, 1), (std::vector<std::uint32_t>{2}));
    EXPECT_EQ(face_of(*mesh, 2), (std::vector<std::uint32_t>{}));
    EXPECT_EQ(face_of(*mesh, 3), (std::vector<std::uint32_t>{0, 1, 2, 1}));
    EXPECT_EQ(face_of(*mesh, 4), (std::vector<std::uint32_t>{0, 3, 3}));
}

TEST(ObjReader, ReadsPointsAndPolylines) {
    const Result<Mesh> mesh = parse_obj(std::string(k_square) +
                                        "vt 0 0\nvt 1 1\n"
                                        "l 1 2 3\nl 4/1 -4/2\np 2\np 3 -1\nf 1 2 3\n");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->line_count(), 2u);
    EXPECT_EQ(std::vector<std::uint32_t>(mesh->line(0).begin(), mesh->line(0).end()),
              (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(std::vector<std::uint32_t>(mesh->line(1).begin(), mesh->line(1).end()),
              (std::vector<std::uint32_t>{3, 0}));
    EXPECT_EQ(mesh->point_indices, (std::vector<std::uint32_t>{1, 2, 3}));
    EXPECT_EQ(mesh->face_count(), 1u);
}

TEST(ObjReader, PointsAndLinesObeyTheIndexRules) {
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "l 1\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "line 0", "at least 2"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "l 1 2\nl 1 5\n"),
                           ErrorCode::invalid_mesh,
                           {"bad.obj", "line 6", "line 1", "index 5 is out of range"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "p\n"), ErrorCode::parse_error,
                           {"bad.obj", "line 5", "point 0", "no vertex"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "p 0\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "point 0", "index 0"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "p -5\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 5", "point 0", "-5"}));
    // A forward reference the file never satisfies, found by the second pass.
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 0\np 1 7\nv 1 0 0\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 2", "point 1", "index 7"}));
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
    // the last line is cut inside a vertex, then inside a face's corner. (A face cut after a
    // corner is a face of fewer vertices, which files may hold.)
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 0\nv 1 0"), ErrorCode::parse_error,
                           {"bad.obj", "line 2", "vertex 1", "coordinate z"}));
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

TEST(ObjReader, FreeFormGeometryIsRefusedNotDropped) {
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "curv 0 1 1 2\n"),
                           ErrorCode::parse_error, {"bad.obj", "line 5", "'curv'", "free-form"}));
    EXPECT_TRUE(fails_with(parse_obj(std::string(k_square) + "surf 0 1 0 1 1 2 3 4\n"),
                           ErrorCode::parse_error, {"bad.obj", "line 5", "'surf'"}));
}

NotKept not_kept_of(const std::string& text) {
    const Result<MeshContents> contents = parse_mesh_contents(text, MeshFormat::obj, "a.obj");
    EXPECT_TRUE(contents.ok()) << contents.error().message;
    return contents.ok() ? contents->not_kept : NotKept{};
}

TEST(ObjReader, ReportsWhatItDoesNotKeepWithCounts) {
    std::string text = "mtllib a.mtl\no thing\ng g1\ns 1\nusemtl red\n";
    for (int i = 0; i < 1234; ++i)
        text += "vt 0.5 0.5\n";
    text += "vn 0 0 1\nvn 0 0 1\nvp 0.5\n";
    text += "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0\ng g2\nf 1/1/1 2/2/2 3//1\nf 1 2 3\n";
    // vt, vn, g, o, s, usemtl and mtllib are kept now (attributes and metadata); colours on
    // only some vertices and vp are not.
    EXPECT_EQ(not_kept_of(text), (NotKept{
                                     "OBJ vertex colours (v x y z r g b, 2 vertices)",
                                     "OBJ parameter-space vertices (vp, 1 line)",
                                 }));
    // Tables and statements no face uses stay reported, as do texture indices of lines.
    EXPECT_EQ(not_kept_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1 2 3\ng late\n"
                          "l 1/1 2/1\n"),
              (NotKept{"OBJ texture coordinates (vt, 1 line)", "OBJ normals (vn, 1 line)",
                       "OBJ groups (g, 1 line)",
                       "OBJ texture indices of lines and points (l v/vt, 2 corners)"}));
    // What the mesh holds whole is not reported, and neither are comments or w = 1.
    EXPECT_EQ(not_kept_of("# made by hand\nv 0 0 0 1\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\np 3\n"),
              NotKept{});
}

TEST(ObjReader, BackslashContinuesALine) {
    // Line 4's statement goes on after CRLF onto the empty line 5; an ignored statement's
    // continuation (lines 10-11) is skipped with it.
    const std::string text =
        "v 0 0 0\nv 1 0 \\\n 0\nv 1 1 0\\\r\n\nv 0 1 0\nf 1 2 \\\n3 \\\r\n4\n"
        "vt 0 \\\n 0\n";
    const Result<Mesh> mesh = parse_obj(text);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->vertex_count(), 4u);
    EXPECT_EQ(mesh->positions[1], (Vec3d{1, 0, 0}));
    ASSERT_EQ(mesh->face_count(), 1u);
    EXPECT_EQ(face_of(*mesh, 0), (std::vector<std::uint32_t>{0, 1, 2, 3}));
    // Errors count lines as an editor shows them: the bad index is on line 13.
    EXPECT_TRUE(fails_with(parse_obj(text + "f 1 \\\n2 99\n"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 13", "index 99"}));
}

TEST(ObjReader, AcceptsCrOnlyLineEndsCommentsAtLineEndsAndAByteOrderMark) {
    const Result<Mesh> mesh =
        parse_obj("\xEF\xBB\xBFv 0 0 0 # origin\rv 1 0 0\t \rv 0 1 0\r\r# note\rf 1 2 3# tight\r");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->vertex_count(), 3u);
    ASSERT_EQ(mesh->face_count(), 1u);
    EXPECT_TRUE(fails_with(parse_obj("v 0 0 0\rv 1 0 0\rf 1 2 3\r"), ErrorCode::invalid_mesh,
                           {"bad.obj", "line 3", "index 3"}));
}

}  // namespace
}  // namespace pmc::io

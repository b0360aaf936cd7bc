// OFF reading: the accepted variants (as common tools write them), faces of any degree, what is
// reported as not kept, and every rule against garbage with the file and line named.

#include <string>

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "pmc/io/mesh_file.hpp"
#include "temp_dir.hpp"

namespace pmc::io {
namespace {

using test::fails_with;

Result<Mesh> parse_off(const std::string& text) {
    return parse_mesh(text, MeshFormat::off, "bad.off");
}

constexpr const char* k_tetrahedron =
    "OFF\n"
    "4 4 6\n"
    "0 0 0\n"
    "1 0 0\n"
    "0 1 0\n"
    "0 0 1\n"
    "3 0 2 1\n"
    "3 0 1 3\n"
    "3 1 2 3\n"
    "3 2 0 3\n";

TEST(OffReader, ReadsAPlainFile) {
    const Result<Mesh> mesh = parse_off(k_tetrahedron);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->vertex_count(), 4u);
    ASSERT_EQ(mesh->face_count(), 4u);
    EXPECT_EQ(std::vector<std::uint32_t>(mesh->face(3).begin(), mesh->face(3).end()),
              (std::vector<std::uint32_t>{2, 0, 3}));
    EXPECT_EQ(mesh->positions[3][2], 1.0);
}

TEST(OffReader, AcceptsCommentsBlankLinesCrlfAndPolygons) {
    const Result<Mesh> mesh = parse_off(
        "# a comment before the keyword\r\n"
        "OFF # trailing comment\r\n"
        "\r\n"
        "5 2\r\n"  // no edge count
        "# vertices\r\n"
        "0 0 0\r\n"
        "1 0 0   \r\n"
        "\t1 1 0\r\n"
        "0 1 0 # corner\r\n"
        "+0.5 .5 1e0\r\n"
        "4 0 1 2 3\r\n"
        "\r\n"
        "3 0 1 4 255 0 0\r\n");  // a face colour, reported as not kept
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->vertex_count(), 5u);
    EXPECT_EQ(mesh->face_count(), 2u);
    EXPECT_EQ(mesh->face_degree(0), 4u);
    EXPECT_EQ(mesh->positions[4][0], 0.5);
}

TEST(OffReader, AcceptsCountsOnTheKeywordLineAndNoKeyword) {
    const Result<Mesh> same_line = parse_off("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    ASSERT_TRUE(same_line.ok()) << same_line.error().message;
    EXPECT_EQ(same_line->face_count(), 1u);
    const Result<Mesh> bare = parse_off("3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2");  // no final \n
    ASSERT_TRUE(bare.ok()) << bare.error().message;
    EXPECT_EQ(bare->face_count(), 1u);
}

TEST(OffReader, AcceptsVariantsWithVertexExtras) {
    const Result<Mesh> noff =
        parse_off("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
    ASSERT_TRUE(noff.ok()) << noff.error().message;
    const Result<Mesh> coff =
        parse_off("COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0\n0 1 0 0 0 1 1\n3 0 1 2\n");
    ASSERT_TRUE(coff.ok()) << coff.error().message;
    const Result<Mesh> four = parse_off("4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n");
    ASSERT_TRUE(four.ok()) << four.error().message;
    EXPECT_EQ(four->positions[1][0], 1.0);
    const Result<Mesh> n3 = parse_off("nOFF\n3\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    ASSERT_TRUE(n3.ok()) << n3.error().message;
}

TEST(OffReader, RefusesVariantsThatWouldChangeTheMesh) {
    EXPECT_TRUE(fails_with(parse_off("4OFF\n3 1 0\n0 0 0 2\n1 0 0 1\n0 1 0 1\n3 0 1 2\n"),
                           ErrorCode::invalid_mesh, {"bad.off", "line 3", "vertex 0", "w"}));
    EXPECT_TRUE(fails_with(parse_off("nOFF\n4\n3 1 0\n"), ErrorCode::parse_error,
                           {"bad.off", "line 2", "dimension 4"}));
    EXPECT_TRUE(fails_with(parse_off("OFF BINARY\n"), ErrorCode::parse_error,
                           {"bad.off", "line 1", "binary"}));
}

TEST(OffReader, TooFewVerticesIsAnErrorNamingTheLine) {
    // The header says 4 vertices, the body holds 3 and then the faces.
    EXPECT_TRUE(fails_with(parse_off("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                           ErrorCode::parse_error, {"bad.off", "line 6", "vertex 3"}));
}

TEST(OffReader, TooFewFacesIsAnError) {
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                           ErrorCode::parse_error, {"bad.off", "line 7", "1 of the 2 faces"}));
}

TEST(OffReader, MoreRecordsThanTheHeaderDeclaresIsAnError) {
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"),
                           ErrorCode::parse_error, {"bad.off", "line 7", "after the 1 faces"}));
}

TEST(OffReader, IndexOutOfRange) {
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
                           ErrorCode::invalid_mesh,
                           {"bad.off", "line 6", "face 0", "index 3 is out of range"}));
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
                           ErrorCode::invalid_mesh, {"bad.off", "line 6", "-1"}));
    EXPECT_TRUE(
        fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999999999999999\n"),
                   ErrorCode::invalid_mesh, {"bad.off", "line 6", "out of range"}));
}

TEST(OffReader, KeepsFacesOfAnyDegreeAndRepeatedVertices) {
    // "0" is a face without vertices: kept, as the file says (mesh_file.hpp).
    const Result<Mesh> mesh =
        parse_off("OFF\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 0 1\n1 3\n0\n4 0 1 3 1\n0 255 0 0\n");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->face_count(), 5u);
    EXPECT_EQ(mesh->face_offsets, (std::vector<std::uint32_t>{0, 2, 3, 3, 7, 7}));
    EXPECT_EQ(mesh->face_indices, (std::vector<std::uint32_t>{0, 1, 3, 0, 1, 3, 1}));
}

TEST(OffReader, NanAndInfiniteCoordinates) {
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 0 0\n0 0 0\nnan 0 0\n0 1 0\n"),
                           ErrorCode::invalid_mesh, {"bad.off", "line 4", "vertex 1", "NaN"}));
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 0 0\n0 0 0\n1 0 0\n0 -inf 0\n"),
                           ErrorCode::invalid_mesh, {"bad.off", "line 5", "vertex 2", "infinite"}));
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 0 0\n0 0 0\n1 0 1e999\n0 1 0\n"),
                           ErrorCode::invalid_mesh, {"bad.off", "line 4", "out of range"}));
}

TEST(OffReader, TruncatedBody) {
    // Cut in the middle of a face line.
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1"),
                           ErrorCode::parse_error,
                           {"bad.off", "line 6", "face 0", "expected 3 vertex indices, found 2"}));
    // Cut in the middle of a vertex line.
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0.25 0.5 1.5\n1.25 0.5 1.5\n0.25 1.5"),
                           ErrorCode::parse_error,
                           {"bad.off", "line 5", "vertex 2", "coordinate z"}));
    // Cut so short that the counts cannot be right: refused before the body is read.
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1"), ErrorCode::parse_error,
                           {"bad.off", "line 2", "only 15 bytes follow"}));
}

TEST(OffReader, GarbageTokens) {
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0x1 0\n0 1 0\n3 0 1 2\n"),
                           ErrorCode::parse_error, {"bad.off", "line 4", "vertex 1", "'0x1'"}));
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0 7\n0 1 0\n3 0 1 2\n"),
                           ErrorCode::parse_error, {"bad.off", "line 4", "'7'"}));
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n"),
                           ErrorCode::parse_error, {"bad.off", "line 6", "'2.5'"}));
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 x\n"),
                           ErrorCode::parse_error, {"bad.off", "line 6", "'x'"}));
    EXPECT_TRUE(fails_with(parse_off("MESH\n3 1 0\n"), ErrorCode::parse_error,
                           {"bad.off", "line 1", "'MESH'"}));
    EXPECT_TRUE(fails_with(parse_off("OFF\nthree 1 0\n"), ErrorCode::parse_error,
                           {"bad.off", "line 2", "vertex count"}));
    EXPECT_TRUE(fails_with(parse_off(""), ErrorCode::parse_error, {"bad.off", "empty"}));
}

TEST(OffReader, HostileCountsFailFastWithoutAllocating) {
    // 10^15 vertices cannot fit in the few bytes that follow; this must not try to reserve.
    EXPECT_TRUE(fails_with(parse_off("OFF\n1000000000000000 1 0\n0 0 0\n"), ErrorCode::parse_error,
                           {"bad.off", "line 2", "1000000000000000"}));
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 18446744073709551615 0\n0 0 0\n"),
                           ErrorCode::parse_error, {"bad.off", "faces"}));
    EXPECT_TRUE(fails_with(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n"),
                           ErrorCode::parse_error, {"bad.off", "line 6", "found 3"}));
}

NotKept not_kept_of(const std::string& text) {
    const Result<MeshContents> contents = parse_mesh_contents(text, MeshFormat::off, "a.off");
    EXPECT_TRUE(contents.ok()) << contents.error().message;
    return contents.ok() ? contents->not_kept : NotKept{};
}

TEST(OffReader, ReportsOnlyTheExtrasItCannotKeep) {
    // Colours of 3 values on some vertices and 4 on others have no one shape.
    EXPECT_EQ(not_kept_of("COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0\n0 1 0 0 0 1 1\n3 0 1 2\n"),
              NotKept{"OFF vertex colours (3 values on some vertices, 4 on others) (C, 3 "
                      "vertices)"});
    EXPECT_EQ(not_kept_of("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n"),
              NotKept{});
    EXPECT_EQ(not_kept_of("STOFF\n3 1\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2 0.5 0.5 0.5\n"),
              NotKept{});
    // A single value after a face's indices is a colour-map index, not a colour.
    EXPECT_EQ(not_kept_of("OFF\n3 2\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 7\n3 0 2 1 7\n"),
              NotKept{"OFF face colours (2 faces)"});
    EXPECT_EQ(not_kept_of(k_tetrahedron), NotKept{});
}

TEST(OffReader, AcceptsFilesAsCommonToolsWriteThem) {
    // A byte-order mark, CR-only line ends, tabs, trailing blanks, comments everywhere and the
    // counts on the keyword line.
    const Result<Mesh> mesh =
        parse_off("\xEF\xBB\xBFOFF\t3 1 0 # counts\r# c\r0\t0 0  \r1 0 0# x\r\r0 1 0\r3\t0 1 2 \r");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->vertex_count(), 3u);
    EXPECT_EQ(mesh->face_count(), 1u);
    // Lines still count right with CR alone: the bad index is on line 7.
    EXPECT_TRUE(fails_with(parse_off("OFF\r3 1 0\r0 0 0\r1 0 0\r\r0 1 0\r3 0 1 3\r"),
                           ErrorCode::invalid_mesh, {"bad.off", "line 7", "index 3"}));
}

class OffFileTest : public test::TempDirTest {};

TEST_F(OffFileTest, AByteOrderMarkDoesNotUpsetTheHeadCheck) {
    const auto path =
        temp_dir().write_file("bom.off", "\xEF\xBB\xBFOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const Result<MeshContents> contents = read_mesh_contents(path);
    ASSERT_TRUE(contents.ok()) << contents.error().message;
    EXPECT_EQ(contents->mesh.face_count(), 1u);
}

TEST_F(OffFileTest, ErrorsFromAFileNameItsPath) {
    const auto path =
        temp_dir().write_file("broken.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n");
    const Result<Mesh> mesh = read_mesh_file(path);
    EXPECT_TRUE(fails_with(mesh, ErrorCode::invalid_mesh, {path.string(), "line 6"}));
}

}  // namespace
}  // namespace pmc::io

// PLY reading in all three encodings: property layouts, skipped elements (reported as not
// kept), edges, triangle strips, faces of any degree, headers with CR or CRLF line ends, and
// the rules against garbage with the file and the line (ASCII) or record (binary) named.

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "pmc/io/mesh_file.hpp"

namespace pmc::io {
namespace {

using test::fails_with;
using test::PlyBytes;

Result<Mesh> parse_ply(const std::string& bytes) {
    return parse_mesh(bytes, MeshFormat::ply, "bad.ply");
}

std::vector<std::uint32_t> face_of(const Mesh& mesh, std::size_t f) {
    return {mesh.face(f).begin(), mesh.face(f).end()};
}

std::string ascii_header(int vertices, int faces) {
    return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(vertices) +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
           std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

// Lines 1-9 are the header, so the first vertex is on line 10.
const std::string k_square_vertices = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";

TEST(PlyAsciiReader, ReadsVerticesWithExtraPropertiesAndSkipsOtherElements) {
    const std::string text =
        "ply\r\n"
        "format ascii 1.0\r\n"
        "comment made by hand\r\n"
        "obj_info nothing\r\n"
        "element vertex 4\r\n"
        "property uchar red\r\n"
        "property double z\r\n"
        "property list uchar float extra\r\n"
        "property double y\r\n"
        "property float x\r\n"
        "element edge 2\r\n"
        "property int vertex1\r\n"
        "property int vertex2\r\n"
        "element face 2\r\n"
        "property uchar flags\r\n"
        "property list ushort uint vertex_index\r\n"
        "property list uchar float texcoord\r\n"
        "end_header\r\n"
        "255 0.5 2 1.5 2.5 0.25 -1\r\n"
        "0 1 0 2 3\r\n"
        "7 2 3 9 9 9 3 2\r\n"
        "1 3 1 9 4.5 4\r\n"
        "0 1\r\n"
        "1 2\r\n"
        "1 3 0 1 2 0\r\n"
        "0 4 0 1 2 3 8 0 0 1 0 1 1 0 1\r\n";
    const Result<Mesh> mesh = parse_ply(text);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->vertex_count(), 4u);
    EXPECT_EQ(mesh->positions[0], (Vec3d{-1, 0.25, 0.5}));
    EXPECT_EQ(mesh->positions[3], (Vec3d{4, 4.5, 3}));
    ASSERT_EQ(mesh->face_count(), 2u);
    EXPECT_EQ(face_of(*mesh, 0), (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(face_of(*mesh, 1), (std::vector<std::uint32_t>{0, 1, 2, 3}));
    // The edge element is read as two-vertex lines.
    EXPECT_EQ(mesh->line_offsets, (std::vector<std::uint32_t>{0, 2, 4}));
    EXPECT_EQ(mesh->line_indices, (std::vector<std::uint32_t>{0, 1, 1, 2}));
    const Result<MeshContents> contents = parse_mesh_contents(text, MeshFormat::ply, "a.ply");
    ASSERT_TRUE(contents.ok()) << contents.error().message;
    // red and flags are scalar attributes, texcoord a corner one (face 0 has none), the
    // comment and obj_info lines metadata; the vertex list is not kept.
    EXPECT_EQ(contents->not_kept, (NotKept{"PLY vertex property extra (list uchar float)"}));
    ASSERT_EQ(contents->mesh.attributes.size(), 3u);
    EXPECT_EQ(contents->mesh.attributes[0].name, "red");
    EXPECT_EQ(contents->mesh.attributes[0].values, (std::vector<double>{255, 0, 7, 1}));
    EXPECT_EQ(contents->mesh.attributes[1].name, "flags");
    EXPECT_EQ(contents->mesh.attributes[1].scope, AttributeScope::face);
    const MeshAttribute& texcoord = contents->mesh.attributes[2];
    EXPECT_EQ(texcoord.scope, AttributeScope::corner);
    EXPECT_EQ(texcoord.rows(), 4u);
    const std::uint32_t none = MeshAttribute::k_no_row;
    EXPECT_EQ(texcoord.corners, (std::vector<std::uint32_t>{none, none, none, 0, 1, 2, 3}));
    EXPECT_EQ(contents->mesh.metadata,
              (std::vector<MetadataLine>{{"comment", "made by hand"}, {"obj_info", "nothing"}}));
}

TEST(PlyAsciiReader, ReportsOtherElementsAndEdgeProperties) {
    const std::string text =
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nelement edge 1\nproperty int vertex1\nproperty int vertex2\n"
        "property uchar red\nelement material 2\nproperty float shine\nelement empty 0\n"
        "property float nothing\nend_header\n0 0 0\n1 0 0\n1 0 9\n0.5\n0.25\n";
    const Result<MeshContents> contents = parse_mesh_contents(text, MeshFormat::ply, "a.ply");
    ASSERT_TRUE(contents.ok()) << contents.error().message;
    EXPECT_EQ(contents->mesh.line_count(), 1u);
    EXPECT_EQ(contents->not_kept,
              (NotKept{"PLY edge property red (uchar)", "PLY element material (2 records)"}));
    // An edge index is checked like a face's.
    EXPECT_TRUE(fails_with(
        parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                  "property float z\nelement edge 1\nproperty int vertex1\nproperty int vertex2\n"
                  "end_header\n0 0 0\n0 1\n"),
        ErrorCode::invalid_mesh, {"bad.ply", "line 12", "edge 0", "index 1 is out of range"}));
}

TEST(PlyAsciiReader, AcceptsHeadersWithCrOnlyLineEndsTabsAndAByteOrderMark) {
    const std::string text =
        "\xEF\xBB\xBFply \rformat\tascii 1.0\relement vertex 3\rproperty float x\r"
        "property float y\rproperty float z \relement face 1\r"
        "property list uchar int vertex_indices\rend_header\r0 0 0\r1 0 0\r0 1 0\r3 0 1 2\r";
    const Result<Mesh> mesh = parse_ply(text);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->face_count(), 1u);
}

TEST(PlyAsciiReader, TooFewRecordsIsAnErrorNamingTheLine) {
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(5, 1) + k_square_vertices + "3 0 1 2\n"),
                           ErrorCode::parse_error, {"bad.ply", "line 14", "vertex 4"}));
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(4, 2) + k_square_vertices + "3 0 1 2\n"),
                           ErrorCode::parse_error,
                           {"bad.ply", "line 15", "1 of the 2 'face' records"}));
}

TEST(PlyAsciiReader, MoreRecordsThanDeclaredIsAnError) {
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(4, 1) + k_square_vertices + "3 0 1 2\n3 0 2 3\n"),
                           ErrorCode::parse_error,
                           {"bad.ply", "line 15", "after the last element"}));
}

TEST(PlyAsciiReader, IndexOutOfRange) {
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(4, 1) + k_square_vertices + "3 0 1 4\n"),
                           ErrorCode::invalid_mesh,
                           {"bad.ply", "line 14", "face 0", "index 4 is out of range"}));
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(4, 1) + k_square_vertices + "3 0 -1 2\n"),
                           ErrorCode::invalid_mesh, {"bad.ply", "line 14", "index -1"}));
}

TEST(PlyAsciiReader, KeepsFacesOfAnyDegreeAndRepeatedVertices) {
    const Result<Mesh> mesh =
        parse_ply(ascii_header(4, 4) + k_square_vertices + "2 0 1\n4 0 1 3 0\n0\n1 2\n");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->face_offsets, (std::vector<std::uint32_t>{0, 2, 6, 6, 7}));
    EXPECT_EQ(mesh->face_indices, (std::vector<std::uint32_t>{0, 1, 0, 1, 3, 0, 2}));
}

TEST(PlyAsciiReader, NanAndInfiniteCoordinates) {
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(2, 0) + "0 0 0\n0 nan 0\n"),
                           ErrorCode::invalid_mesh, {"bad.ply", "line 11", "vertex 1", "NaN"}));
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(2, 0) + "0 0 0\n0 0 -inf\n"),
                           ErrorCode::invalid_mesh, {"bad.ply", "line 11", "infinite"}));
}

TEST(PlyAsciiReader, TruncatedBody) {
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(4, 1) + k_square_vertices + "3 0 1"),
                           ErrorCode::parse_error,
                           {"bad.ply", "line 14", "face 0", "vertex index"}));
}

TEST(PlyAsciiReader, GarbageTokens) {
    EXPECT_TRUE(
        fails_with(parse_ply(ascii_header(4, 1) + "0 0 0\n1 0 0\n1 one 0\n0 1 0\n3 0 1 2\n"),
                   ErrorCode::parse_error, {"bad.ply", "line 12", "vertex 2", "'one'"}));
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(4, 1) + k_square_vertices + "3 0 1 2 extra\n"),
                           ErrorCode::parse_error, {"bad.ply", "line 14", "'extra'"}));
    EXPECT_TRUE(fails_with(parse_ply(ascii_header(4, 1) + k_square_vertices + "300 0 1 2\n"),
                           ErrorCode::parse_error, {"bad.ply", "line 14", "uchar"}));
}

TEST(PlyHeader, MalformedHeadersAreErrorsNamingTheLine) {
    EXPECT_TRUE(fails_with(parse_ply("plx\n"), ErrorCode::parse_error, {"bad.ply", "line 1"}));
    EXPECT_TRUE(fails_with(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\n"),
                           ErrorCode::parse_error, {"bad.ply", "end_header"}));
    EXPECT_TRUE(fails_with(parse_ply("ply\nformat ascii 2.0\nend_header\n"), ErrorCode::parse_error,
                           {"bad.ply", "line 2", "version"}));
    EXPECT_TRUE(fails_with(parse_ply("ply\nformat ascii 1.0\nproperty float x\nend_header\n"),
                           ErrorCode::parse_error, {"bad.ply", "line 3", "before any element"}));
    EXPECT_TRUE(fails_with(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\n"
                                     "property float128 x\nend_header\n"),
                           ErrorCode::parse_error, {"bad.ply", "line 4", "float128"}));
    EXPECT_TRUE(fails_with(parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                     "property float y\nend_header\n0 0\n"),
                           ErrorCode::parse_error, {"bad.ply", "line 3", "'z'"}));
    EXPECT_TRUE(fails_with(parse_ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                                     "property float y\nproperty float z\nelement face 0\n"
                                     "property list float int vertex_indices\nend_header\n"),
                           ErrorCode::parse_error, {"bad.ply", "line 8", "integer"}));
    EXPECT_TRUE(fails_with(parse_ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                                     "property float y\nproperty float z\nelement face 0\n"
                                     "property list uchar int corners\nend_header\n"),
                           ErrorCode::parse_error, {"bad.ply", "line 7", "vertex_indices"}));
    EXPECT_TRUE(fails_with(parse_ply("ply\nformat ascii 1.0\nelement face 0\nend_header\n"),
                           ErrorCode::parse_error, {"bad.ply", "'vertex'"}));
    EXPECT_TRUE(fails_with(parse_ply("ply\nformat ascii 1.0\nbogus\nend_header\n"),
                           ErrorCode::parse_error, {"bad.ply", "line 3", "'bogus'"}));
}

TEST(PlyHeader, HostileCountsFailFastWithoutAllocating) {
    // A PLY claiming 10^15 vertices in a file of a few hundred bytes, in each encoding.
    for (const char* encoding : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        std::string text = std::string("ply\nformat ") + encoding +
                           " 1.0\nelement vertex 1000000000000000\nproperty float x\n"
                           "property float y\nproperty float z\nend_header\n";
        text.append(1024, '\0');
        EXPECT_TRUE(fails_with(parse_ply(text), ErrorCode::parse_error,
                               {"bad.ply", "line 3", "1000000000000000"}))
            << encoding;
    }
    // An unused element with 2^64 - 1 records of no properties must not loop either.
    const std::string empty_records =
        "ply\nformat binary_little_endian 1.0\nelement nothing 18446744073709551615\n"
        "element vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    EXPECT_TRUE(parse_ply(empty_records).ok());
}

// --- binary ----------------------------------------------------------------------------------

std::string binary_header(bool big, const std::string& vertex_properties, int vertices,
                          const std::string& face_property, int faces) {
    return std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
           " 1.0\nelement vertex " + std::to_string(vertices) + "\n" + vertex_properties +
           "element face " + std::to_string(faces) + "\n" + face_property + "end_header\n";
}

const std::string k_float_xyz = "property float x\nproperty float y\nproperty float z\n";
const std::string k_uchar_int_list = "property list uchar int vertex_indices\n";

PlyBytes square_vertices(bool big) {
    PlyBytes bytes(big);
    const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (const auto& p : xyz)
        bytes.put(p[0]).put(p[1]).put(p[2]);
    return bytes;
}

class PlyBinaryReader : public ::testing::TestWithParam<bool> {
  protected:
    bool big() const { return GetParam(); }
    std::string square(int faces, PlyBytes face_bytes) const {
        return binary_header(big(), k_float_xyz, 4, k_uchar_int_list, faces) +
               square_vertices(big()).str() + face_bytes.str();
    }
    PlyBytes body() const { return PlyBytes(big()); }
};

INSTANTIATE_TEST_SUITE_P(Endianness, PlyBinaryReader, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& param_info) {
                             return param_info.param ? "BigEndian" : "LittleEndian";
                         });

TEST_P(PlyBinaryReader, ReadsAnyPropertyOrderTypesAndSkippedLists) {
    const std::string header = std::string("ply\nformat ") +
                               (big() ? "binary_big_endian" : "binary_little_endian") +
                               " 1.0\n"
                               "element vertex 3\n"
                               "property double z\n"
                               "property list uchar short normals\n"
                               "property short y\n"
                               "property double x\n"
                               "property uchar alpha\n"
                               "element material 2\n"
                               "property int id\n"
                               "property float shine\n"
                               "element face 1\n"
                               "property int8 tag\n"
                               "property list uint16 uint32 vertex_indices\n"
                               "property list int int ignored\n"
                               "end_header\n";
    PlyBytes bytes = body();
    for (int v = 0; v < 3; ++v) {
        bytes.put(0.1 * v).put<std::uint8_t>(2).put<std::int16_t>(7).put<std::int16_t>(8);
        bytes.put<std::int16_t>(static_cast<std::int16_t>(-v)).put(1.0 / 3.0 + v);
        bytes.put<std::uint8_t>(255);
    }
    bytes.put<std::int32_t>(1).put(0.5f).put<std::int32_t>(2).put(0.25f);
    bytes.put<std::int8_t>(-3).put<std::uint16_t>(3).put<std::uint32_t>(2).put<std::uint32_t>(1);
    bytes.put<std::uint32_t>(0).put<std::int32_t>(1).put<std::int32_t>(42);
    const Result<Mesh> mesh = parse_ply(header + bytes.str());
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->vertex_count(), 3u);
    EXPECT_EQ(mesh->positions[2], (Vec3d{1.0 / 3.0 + 2, -2.0, 0.1 * 2}));
    ASSERT_EQ(mesh->face_count(), 1u);
    EXPECT_EQ(face_of(*mesh, 0), (std::vector<std::uint32_t>{2, 1, 0}));
}

TEST_P(PlyBinaryReader, ReadsEveryIntegerIndexType) {
    for (const char* count_type : {"char", "uchar", "short", "ushort", "int", "uint", "int8",
                                   "uint8", "int16", "uint16", "int32", "uint32"}) {
        for (const char* index_type : {"char", "uchar", "short", "ushort", "int", "uint"}) {
            const std::string list =
                std::string("property list ") + count_type + " " + index_type + " vertex_indices\n";
            PlyBytes bytes = square_vertices(big());
            auto put_as = [&bytes](const char* type, int value) {
                const std::string t = type;
                if (t == "char" || t == "int8")
                    bytes.put(static_cast<std::int8_t>(value));
                if (t == "uchar" || t == "uint8")
                    bytes.put(static_cast<std::uint8_t>(value));
                if (t == "short" || t == "int16")
                    bytes.put(static_cast<std::int16_t>(value));
                if (t == "ushort" || t == "uint16")
                    bytes.put(static_cast<std::uint16_t>(value));
                if (t == "int" || t == "int32")
                    bytes.put(static_cast<std::int32_t>(value));
                if (t == "uint" || t == "uint32")
                    bytes.put(static_cast<std::uint32_t>(value));
            };
            put_as(count_type, 4);
            for (const int v : {3, 2, 1, 0})
                put_as(index_type, v);
            const Result<Mesh> mesh =
                parse_ply(binary_header(big(), k_float_xyz, 4, list, 1) + bytes.str());
            ASSERT_TRUE(mesh.ok())
                << count_type << "/" << index_type << ": " << mesh.error().message;
            EXPECT_EQ(face_of(*mesh, 0), (std::vector<std::uint32_t>{3, 2, 1, 0}));
        }
    }
}

TEST_P(PlyBinaryReader, TooFewRecordsIsATruncationNamingTheRecord) {
    PlyBytes faces = body();
    faces.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
    EXPECT_TRUE(fails_with(parse_ply(square(2, faces)), ErrorCode::parse_error,
                           {"bad.ply", "face 1 (binary body)"}));
}

TEST_P(PlyBinaryReader, MoreBytesThanDeclaredIsAnError) {
    PlyBytes faces = body();
    for (int f = 0; f < 2; ++f) {
        faces.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
    }
    EXPECT_TRUE(fails_with(parse_ply(square(1, faces)), ErrorCode::parse_error,
                           {"bad.ply", "13 bytes follow the last element"}));
}

TEST_P(PlyBinaryReader, IndexOutOfRange) {
    PlyBytes faces = body();
    faces.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
    faces.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(4).put<std::int32_t>(2);
    EXPECT_TRUE(fails_with(parse_ply(square(2, faces)), ErrorCode::invalid_mesh,
                           {"bad.ply", "face 1 (binary body)", "index 4 is out of range"}));
    PlyBytes negative = body();
    negative.put<std::uint8_t>(3).put<std::int32_t>(0).put<std::int32_t>(-7).put<std::int32_t>(2);
    EXPECT_TRUE(fails_with(parse_ply(square(1, negative)), ErrorCode::invalid_mesh,
                           {"bad.ply", "face 0 (binary body)", "index -7"}));
}

TEST_P(PlyBinaryReader, KeepsFacesOfAnyDegreeAndRepeatedVertices) {
    PlyBytes faces = body();
    faces.put<std::uint8_t>(2).put<std::int32_t>(0).put<std::int32_t>(1);
    faces.put<std::uint8_t>(0);
    faces.put<std::uint8_t>(4).put<std::int32_t>(0).put<std::int32_t>(1);
    faces.put<std::int32_t>(2).put<std::int32_t>(1);
    const Result<Mesh> mesh = parse_ply(square(3, faces));
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->face_offsets, (std::vector<std::uint32_t>{0, 2, 2, 6}));
    EXPECT_EQ(mesh->face_indices, (std::vector<std::uint32_t>{0, 1, 0, 1, 2, 1}));
}

// A binary body right after an end_header ended by CR alone or by CRLF: the body's first byte
// here is 0x0A (the float 0x0000000A read little-endian, or 0x0A000000 big-endian), which must
// not be taken for the LF of a CRLF.
TEST_P(PlyBinaryReader, HeaderLinesMayEndWithCrOrCrlf) {
    for (const std::string_view line_end : {"\r", "\r\n"}) {
        std::string converted;
        for (const char c : binary_header(big(), k_float_xyz, 1, k_uchar_int_list, 0)) {
            if (c == '\n')
                converted += line_end;
            else
                converted += c;
        }
        PlyBytes bytes = body();
        bytes.text(std::string("\x0A\0\0\0", 4)).put(1.0f).put(2.0f);
        const Result<Mesh> mesh = parse_ply(converted + bytes.str());
        ASSERT_TRUE(mesh.ok()) << mesh.error().message;
        ASSERT_EQ(mesh->vertex_count(), 1u);
        float expected = 0;
        const unsigned char raw[4] = {0x0A, 0, 0, 0};
        std::memcpy(&expected, raw, 4);
        if (big() != (std::endian::native == std::endian::big)) {
            const unsigned char swapped[4] = {0, 0, 0, 0x0A};
            std::memcpy(&expected, swapped, 4);
        }
        EXPECT_EQ(mesh->positions[0], (Vec3d{expected, 1.0, 2.0}));
    }
}

TEST_P(PlyBinaryReader, ReadsEdgesOfAnyIntegerType) {
    const std::string header = std::string("ply\nformat ") +
                               (big() ? "binary_big_endian" : "binary_little_endian") +
                               " 1.0\nelement vertex 4\n" + k_float_xyz +
                               "element edge 2\nproperty uchar vertex2\nproperty float weight\n"
                               "property ushort vertex1\nend_header\n";
    PlyBytes bytes = square_vertices(big());
    bytes.put<std::uint8_t>(1).put(0.5f).put<std::uint16_t>(0);
    bytes.put<std::uint8_t>(3).put(0.5f).put<std::uint16_t>(2);
    const Result<MeshContents> contents =
        parse_mesh_contents(header + bytes.str(), MeshFormat::ply, "a.ply");
    ASSERT_TRUE(contents.ok()) << contents.error().message;
    EXPECT_EQ(contents->mesh.line_indices, (std::vector<std::uint32_t>{0, 1, 2, 3}));
    EXPECT_EQ(contents->not_kept, NotKept{"PLY edge property weight (float)"});
}

TEST_P(PlyBinaryReader, NanAndInfiniteCoordinates) {
    for (const float bad :
         {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        PlyBytes bytes = body();
        bytes.put(0.0f).put(0.0f).put(0.0f).put(1.0f).put(bad).put(0.0f);
        const Result<Mesh> mesh =
            parse_ply(binary_header(big(), k_float_xyz, 2, k_uchar_int_list, 0) + bytes.str());
        EXPECT_TRUE(fails_with(mesh, ErrorCode::invalid_mesh,
                               {"bad.ply", "vertex 1 (binary body)", "coordinate y"}));
    }
}

TEST_P(PlyBinaryReader, HugeListCountFailsWithoutReading) {
    PlyBytes faces = body();
    faces.put<std::uint32_t>(0x7fffffff).put<std::int32_t>(0).put<std::int32_t>(1);
    const std::string list = "property list uint int vertex_indices\n";
    EXPECT_TRUE(fails_with(parse_ply(binary_header(big(), k_float_xyz, 4, list, 1) +
                                     square_vertices(big()).str() + faces.str()),
                           ErrorCode::parse_error,
                           {"bad.ply", "face 0 (binary body)", "truncated"}));
}

TEST_P(PlyBinaryReader, EveryTruncatedPrefixFailsCleanly) {
    PlyBytes faces = body();
    faces.put<std::uint8_t>(4).put<std::int32_t>(0).put<std::int32_t>(1);
    faces.put<std::int32_t>(2).put<std::int32_t>(3);
    const std::string whole = square(1, faces);
    ASSERT_TRUE(parse_ply(whole).ok());
    for (std::size_t size = 0; size < whole.size(); ++size) {
        // A fresh allocation of exactly `size` bytes, so the sanitizers see any overread.
        const std::unique_ptr<char[]> prefix(new char[size == 0 ? 1 : size]);
        std::memcpy(prefix.get(), whole.data(), size);
        const Result<Mesh> mesh =
            parse_mesh(std::string_view(prefix.get(), size), MeshFormat::ply, "bad.ply");
        EXPECT_FALSE(mesh.ok()) << "prefix of " << size << " bytes";
        if (!mesh.ok()) {
            EXPECT_EQ(mesh.error().code, ErrorCode::parse_error) << mesh.error().message;
            EXPECT_NE(mesh.error().message.find("bad.ply"), std::string::npos);
        }
    }
}

// --- triangle strips -------------------------------------------------------------------------

std::string strip_file(bool big, const std::string& index_type, const std::vector<int>& strip,
                       int vertices) {
    std::string header =
        std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
        " 1.0\nelement vertex " + std::to_string(vertices) + "\n" + k_float_xyz +
        "element tristrips 1\nproperty list int " + index_type + " vertex_indices\nend_header\n";
    PlyBytes bytes(big);
    for (int v = 0; v < vertices; ++v)
        bytes.put(static_cast<float>(v)).put(0.0f).put(0.0f);
    bytes.put(static_cast<std::int32_t>(strip.size()));
    for (const int index : strip) {
        if (index_type == "int")
            bytes.put(static_cast<std::int32_t>(index));
        if (index_type == "uint")
            bytes.put(static_cast<std::uint32_t>(index));
    }
    return header + bytes.str();
}

TEST_P(PlyBinaryReader, TriangleStripsBecomeConsistentlyOrientedTriangles) {
    // Strip 0 1 2 3 4, restart, strip 5 6 7 with a swap encoded as a repeated vertex.
    const std::vector<int> strip = {0, 1, 2, 3, 4, -1, 5, 6, 7, 7, 8};
    const Result<Mesh> mesh = parse_ply(strip_file(big(), "int", strip, 9));
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->face_count(), 4u);
    EXPECT_EQ(face_of(*mesh, 0), (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_EQ(face_of(*mesh, 1), (std::vector<std::uint32_t>{2, 1, 3}));
    EXPECT_EQ(face_of(*mesh, 2), (std::vector<std::uint32_t>{2, 3, 4}));
    EXPECT_EQ(face_of(*mesh, 3), (std::vector<std::uint32_t>{5, 6, 7}));
    // (6 7 7) and (7 7 8) repeat a vertex and are skipped.
}

TEST_P(PlyBinaryReader, TriangleStripsWithUnsignedIndicesRestartAtTheLargestValue) {
    const std::vector<int> strip = {0, 1, 2, -1, 3, 4, 5};  // -1 is 0xffffffff as uint
    const Result<Mesh> mesh = parse_ply(strip_file(big(), "uint", strip, 6));
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->face_count(), 2u);
    EXPECT_EQ(face_of(*mesh, 1), (std::vector<std::uint32_t>{3, 4, 5}));
}

TEST_P(PlyBinaryReader, TriangleStripIndexOutOfRange) {
    EXPECT_TRUE(fails_with(parse_ply(strip_file(big(), "int", {0, 1, 9}, 3)),
                           ErrorCode::invalid_mesh,
                           {"bad.ply", "tristrips 0 (binary body)", "index 9 is out of range"}));
    EXPECT_TRUE(fails_with(parse_ply(strip_file(big(), "int", {0, 1, -2}, 3)),
                           ErrorCode::invalid_mesh, {"bad.ply", "tristrips 0", "index -2"}));
}

TEST(PlyAsciiReader, TriangleStrips) {
    const std::string text =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement tristrips 1\nproperty list int int vertex_indices\n"
        "end_header\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 2 3\n";
    const Result<Mesh> mesh = parse_ply(text);
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->face_count(), 2u);
    EXPECT_EQ(face_of(*mesh, 1), (std::vector<std::uint32_t>{2, 1, 3}));
}

}  // namespace
}  // namespace pmc::io

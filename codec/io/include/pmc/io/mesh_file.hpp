#pragma once
// Readers and writers for OFF, OBJ and PLY. The readers keep whatever geometry a file says and
// refuse only what is not a mesh: a header count that disagrees with the body, an index out of
// range (or OBJ's index 0), a NaN or infinite coordinate, a syntax error or a truncated body is
// an error naming the file, the element (line or index) and the problem. Kept as the file
// says: faces of any degree (0, 1 and 2 vertices included: an OFF "0" face line is a face with
// no vertex) and faces that repeat a vertex, OBJ points `p` (Mesh::point_indices) and
// polylines `l` of two or more vertices (corners "v" or "v/vt"), PLY `edge` records (vertex1,
// vertex2) as two-vertex lines. Readers only parse; what the codec decimates is checked by
// pmc::validate_mesh (codec/validate.hpp).
//
// Files as common tools write them: "\n", "\r\n" or a lone "\r" ends a line in every format and
// in the PLY header (a binary PLY body starts right after the end_header line's end, whose style
// is that of the header's first line), a UTF-8 byte-order mark may open any file, blanks are
// spaces or tabs, '#' starts a comment anywhere in OFF and OBJ (also at a line's end), and an
// OBJ line ending in a backslash continues on the next.
//
// Nothing is dropped silently: what a file holds that a Mesh does not keep (until attributes,
// #17: OBJ vt vn vp usemtl mtllib g o s and vertex colours, texture and normal indices of
// corners; OFF colours, normals and texture coordinates; PLY properties other than x y z and the
// index lists, comment and obj_info lines, other elements) is listed in MeshContents::not_kept,
// one short item each. PLY: ascii, binary_little_endian and binary_big_endian; lists of any
// integer type; a `tristrips` element (strips separated by -1, or the index type's largest value
// for unsigned types) is converted to triangles, skipping the degenerate strip triangles that
// repeat a vertex (that is how strips encode swaps): the one deliberate conversion a reader
// makes.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"
#include "pmc/io/file.hpp"

namespace pmc::io {

enum class MeshFormat { off, obj, ply };
enum class PlyEncoding { ascii, binary_little_endian, binary_big_endian };

const char* format_name(MeshFormat format);  // "off", "obj", "ply"

// From the extension (case-insensitive): .off, .obj, .ply. invalid_argument otherwise.
Result<MeshFormat> format_from_path(const std::filesystem::path& path);

// What a file held that the Mesh does not keep, one short human-readable item each, e.g.
// "OBJ texture coordinates (vt, 1,234 lines)", "PLY vertex property red (uchar)",
// "PLY comment lines (2 lines)". Empty when the Mesh holds everything the file says.
using NotKept = std::vector<std::string>;

// "item; item; item", for one-line warnings and logs (or joined by another `separator`).
std::string not_kept_text(const NotKept& not_kept, std::string_view separator = "; ");

struct MeshContents {
    Mesh mesh;
    NotKept not_kept;
};

// Parses a whole file held in memory. `name` is used in error messages (usually the path).
Result<MeshContents> parse_mesh_contents(std::string_view bytes, MeshFormat format,
                                         const std::string& name);
// The mesh alone, discarding not_kept: for callers that only measure or test the geometry.
// Whatever archives or converts a user's file takes parse_mesh_contents() and reports.
Result<Mesh> parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name);

struct ReadMeshOptions {
    OpenOptions open;                                    // see file.hpp: links, beneath a root
    std::uint64_t max_bytes = k_default_max_file_bytes;  // larger files are refused unread
};

struct MeshFileBytes {
    MeshFormat format = MeshFormat::off;
    FileBytes bytes;
    FileInfo info;  // of the open file: describes these bytes
};

// A mesh file's bytes, through the file layer (file.hpp: no link followed, nothing but a
// regular file, at most max_bytes). The header is checked against the file's size after the
// first bytes are read and before the rest is (a header claiming 10^9 vertices in a 2 GiB file
// costs 64 KiB), with the parse's own message. The format comes from the extension.
Result<MeshFileBytes> read_mesh_bytes(const std::filesystem::path& path,
                                      const ReadMeshOptions& options = {});

// read_mesh_bytes() then parse_mesh_contents().
Result<MeshContents> read_mesh_contents(const std::filesystem::path& path,
                                        const ReadMeshOptions& options = {});
// The mesh alone (see parse_mesh).
Result<Mesh> read_mesh_file(const std::filesystem::path& path, const ReadMeshOptions& options = {});

struct WriteOptions {
    PlyEncoding ply_encoding = PlyEncoding::binary_little_endian;
};

// Serializes a mesh. Positions are written in the shortest form that reads back to the same
// doubles bit for bit (binary PLY stores float where every coordinate converts exactly). Every
// face is written as it is (any degree, repeated vertices). OBJ writes lines as `l` and points
// as `p`; PLY writes lines as an `edge` element of two-vertex segments (a polyline of more
// vertices becomes its segments) and cannot hold points; OFF holds neither lines nor points.
// What a format cannot hold exactly is named by not_written(): callers must report it.
std::string format_mesh(const Mesh& mesh, MeshFormat format, const WriteOptions& options = {});

// What format_mesh(mesh, format) drops or changes, worded like NotKept: e.g.
// "OFF cannot hold lines (3 polylines dropped)". Empty when the file holds the mesh exactly.
NotKept not_written(const Mesh& mesh, MeshFormat format);

// Writes atomically and durably (write_file_atomically, file.hpp), so a failure leaves no
// partial output. The format comes from the extension. Callers report not_written() first.
Status write_mesh_file(const Mesh& mesh, const std::filesystem::path& path,
                       const WriteOptions& options = {});

}  // namespace pmc::io

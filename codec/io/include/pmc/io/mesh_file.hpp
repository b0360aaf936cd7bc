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
// Attributes (Mesh::attributes, mesh.hpp) and metadata lines (Mesh::metadata) are kept:
// - PLY: the vertex properties red green blue [alpha] (or diffuse_red ...) become one colour
//   attribute, nx ny nz a normal, s t / u v / texture_u texture_v / texture_s texture_t a
//   texture coordinate (each of the file's type, component_names the property names, name
//   "colour", "normal", "texcoord"); a group whose properties do not share one type stays
//   separate scalars; every other scalar vertex property is a scalar attribute named after it.
//   Face scalar properties likewise (face scope: the colour group, the others scalars). The face
//   list `texcoord` (2 x degree values, or none for a face without) is a corner texcoord, one
//   row per corner. comment and obj_info lines are metadata, their text as it is. pmc's own
//   comments (ply_attributes.hpp) carry what PLY has no words for, so that PLY round-trips every
//   attribute:
//     comment pmc-label <property> <text>   the next label (0, 1, ...) of an int face property
//     comment pmc-corner <property> <meaning> <components>   a face list holding a corner
//                                           attribute other than the plain `texcoord`
//     comment pmc-metadata <keyword> <text> a metadata line of another format (OBJ mtllib)
// - OFF: COFF vertex colours (3 or 4 values on every vertex; u8 when every value is an integer
//   0..255, else f32), NOFF normals, STOFF texture coordinates (f32), face colours (3 or 4
//   values on every face), in Geomview's order after x y z: normal, colour, texture.
// - OBJ: vt and vn become corner attributes "vt" and "vn" (the tables as read, f32, 2 or 3 vt
//   components as the file has; each face corner's row, or none), `v x y z r g b` the vertex
//   colour "v colour" (f32) when every vertex has one, usemtl g o s face labels named by the
//   keyword (the statements' texts in first-seen order; -1 for faces before the first), mtllib
//   lines metadata. Only what some face uses becomes an attribute.
// A NaN or infinite attribute value is an error naming the file and the element, as a
// coordinate is, and so are a texture or normal index out of its table (checked once the file
// is read) and a PLY corner list of the wrong length.
//
// Nothing is dropped silently: what a file holds that a Mesh does not keep (OBJ vp and other
// render statements, texture indices of `l` lines, tables and statements no face uses, colours
// on only some vertices, texture or normal indices in a file without any vt or vn line; OFF
// colours of 3 values on some vertices and 4 on others, face values that are not a colour; PLY
// vertex lists and face lists other than the index list and the corner lists, other elements)
// is listed in MeshContents::not_kept, one short item each. PLY: ascii, binary_little_endian and
// binary_big_endian; lists of any integer type; a `tristrips` element (strips separated by -1,
// or the index type's largest value for unsigned types) is converted to triangles, skipping the
// degenerate strip triangles that repeat a vertex (that is how strips encode swaps): the one
// deliberate conversion a reader makes (a file with strips keeps no face properties).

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
// Attributes: PLY writes all of them (vertex and face properties, corner lists, labels and
// metadata through the comments above; the reader gives them back, the vertex attributes first);
// OBJ the first vertex colour (scaled to 0..1 when integer, no alpha), texture coordinate and
// normal (vt vn and f v/vt/vn; a vertex attribute as one row per vertex), the usemtl g o s
// labels (a statement where the value changes) and mtllib lines; OFF the first vertex normal and
// colour ([C][N]OFF) and face colour. Values are written in the shortest text that reads back to
// the same value of their type. What a format cannot hold exactly is named by not_written():
// callers must report it.
std::string format_mesh(const Mesh& mesh, MeshFormat format, const WriteOptions& options = {});

// What format_mesh(mesh, format) drops or changes, worded like NotKept: e.g.
// "OFF cannot hold lines (3 polylines dropped)". Empty when the file holds the mesh exactly.
NotKept not_written(const Mesh& mesh, MeshFormat format);

// Writes atomically and durably (write_file_atomically, file.hpp), so a failure leaves no
// partial output. The format comes from the extension. Callers report not_written() first.
Status write_mesh_file(const Mesh& mesh, const std::filesystem::path& path,
                       const WriteOptions& options = {});

}  // namespace pmc::io

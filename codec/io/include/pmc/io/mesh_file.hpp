#pragma once
// Strict readers and writers for OFF, OBJ and PLY. "Strict" means an archive never stores a
// silently altered mesh: a header count that disagrees with the body, an index out of range,
// a face with fewer than 3 vertices or a repeated vertex, a NaN or infinite coordinate, or a
// truncated body is an error naming the file, the element (line or index) and the problem.
// Readers only parse; manifoldness is checked by pmc::validate_mesh (codec/validate.hpp).
// OBJ texture and normal references (f 1/2/3) are accepted and ignored: positions and faces
// are what pmc archives. PLY: ascii, binary_little_endian and binary_big_endian; face lists
// of any integer type; a `tristrips` element (strips separated by -1, or the index type's
// largest value for unsigned types) is converted to triangles, skipping the degenerate strip
// triangles that repeat a vertex (that is how strips encode swaps): the one deliberate
// conversion a reader makes.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"
#include "pmc/io/file.hpp"

namespace pmc::io {

enum class MeshFormat { off, obj, ply };
enum class PlyEncoding { ascii, binary_little_endian, binary_big_endian };

const char* format_name(MeshFormat format);  // "off", "obj", "ply"

// From the extension (case-insensitive): .off, .obj, .ply. invalid_argument otherwise.
Result<MeshFormat> format_from_path(const std::filesystem::path& path);

// Parses a whole file held in memory. `name` is used in error messages (usually the path).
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

// read_mesh_bytes() then parse_mesh().
Result<Mesh> read_mesh_file(const std::filesystem::path& path, const ReadMeshOptions& options = {});

struct WriteOptions {
    PlyEncoding ply_encoding = PlyEncoding::binary_little_endian;
};

// Serializes a mesh. Positions are written in the shortest form that reads back to the same
// doubles bit for bit (binary PLY stores float where every coordinate converts exactly).
std::string format_mesh(const Mesh& mesh, MeshFormat format, const WriteOptions& options = {});

// Writes atomically and durably (write_file_atomically, file.hpp), so a failure leaves no
// partial output. The format comes from the extension.
Status write_mesh_file(const Mesh& mesh, const std::filesystem::path& path,
                       const WriteOptions& options = {});

}  // namespace pmc::io

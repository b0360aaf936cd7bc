#pragma once
// The per-format readers and writers behind mesh_file.hpp's facade. Each reader parses a whole
// file held in memory (its byte-order mark already removed), enforces the rules of
// mesh_file.hpp and notes what it does not keep in `not_kept`; `name` only labels errors.

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "not_kept_tally.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"
#include "pmc/io/mesh_file.hpp"

namespace pmc::io::detail {

Result<Mesh> parse_off(std::string_view bytes, const std::string& name, NotKeptTally& not_kept);
Result<Mesh> parse_obj(std::string_view bytes, const std::string& name, NotKeptTally& not_kept);
Result<Mesh> parse_ply(std::string_view bytes, const std::string& name, NotKeptTally& not_kept);

// The bytes after a UTF-8 byte-order mark (EF BB BF), which editors and some exporters put at
// the start of text files; the bytes themselves when there is none.
inline std::string_view without_byte_order_mark(std::string_view bytes) {
    constexpr std::string_view k_mark = "\xEF\xBB\xBF";
    return bytes.substr(0, k_mark.size()) == k_mark ? bytes.substr(k_mark.size()) : bytes;
}

// Checks a header, seen in the file's first bytes (`head`), against the size of the whole file
// before the rest is read: a header that declares more records than the file could hold fails
// with the message the full parse would give. A header that does not end within `head` is left
// to the full parse. OBJ has no header counts: its memory grows with what is parsed.
Status check_off_head(std::string_view head, std::uint64_t file_size, const std::string& name);
Status check_ply_head(std::string_view head, std::uint64_t file_size, const std::string& name);

// The writers hold faces as they are; what each cannot hold is listed by not_written_*.
std::string format_off(const Mesh& mesh);
std::string format_obj(const Mesh& mesh);
std::string format_ply(const Mesh& mesh, PlyEncoding encoding);
NotKept not_written_off(const Mesh& mesh);
NotKept not_written_obj(const Mesh& mesh);
NotKept not_written_ply(const Mesh& mesh);

// pmc::Mesh stores vertex indices and face offsets as uint32: a file needing more is refused
// (limit_exceeded) instead of wrapping around.
inline constexpr std::uint64_t k_max_vertices = std::numeric_limits<std::uint32_t>::max();
inline constexpr std::uint64_t k_max_face_indices = std::numeric_limits<std::uint32_t>::max();

// Capacity to reserve for `declared` records when each needs at least `min_bytes` of the
// `available` bytes: a header can claim anything, so never reserve more than the body could
// hold.
inline std::size_t bounded_reserve(std::uint64_t declared, std::size_t available,
                                   std::size_t min_bytes) {
    const std::uint64_t fit = available / (min_bytes == 0 ? 1 : min_bytes) + 1;
    return static_cast<std::size_t>(declared < fit ? declared : fit);
}

}  // namespace pmc::io::detail

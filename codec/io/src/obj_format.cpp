// Wavefront OBJ, positions and polygon faces only, read strictly.
//
// Read: "v x y z" (also "v x y z w" with w = 1, and the common "v x y z r g b" whose colour is
// ignored), "f" with corners "i", "i/t", "i//n", "i/t/n" (and "i/" as some writers emit).
// Indices count from 1; negative indices are relative to the vertices read so far; 0 is an
// error. A face may name a vertex defined further down (checked once the file is read).
// Texture coordinates, normals and the grouping/material statements (vt vn vp g o s usemtl
// mtllib, ...) are accepted and ignored: positions and faces are what pmc archives. Geometry
// pmc cannot store (points "p", lines "l", free-form curves and surfaces) is refused rather
// than dropped, and so is any unknown statement.

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "face_rules.hpp"
#include "formats.hpp"
#include "number_format.hpp"
#include "scan_errors.hpp"
#include "text_scanner.hpp"

namespace pmc::io::detail {

namespace {

constexpr std::array<std::string_view, 16> k_ignored_statements = {
    "vt",  "vn",    "vp",       "g",        "o",          "s",         "usemtl", "mtllib",
    "lod", "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj", "maplib", "usemap"};

constexpr std::array<std::string_view, 16> k_unsupported_statements = {
    "p",    "l",    "curv", "curv2", "surf", "cstype", "deg", "bmat",
    "step", "parm", "trim", "hole",  "scrv", "sp",     "con", "call"};

template <std::size_t N>
bool contains(const std::array<std::string_view, N>& list, std::string_view word) {
    for (const std::string_view entry : list) {
        if (entry == word)
            return true;
    }
    return false;
}

// A face may name a vertex defined further down. Such forward references cannot be checked
// until the end; rather than remembering each one (memory proportional to the file), the
// reader keeps their maximum, and when that turns out to be out of range the file is read a
// second time knowing the final vertex count, which finds the first offending line.
class ObjReader {
  public:
    // `final_vertex_count`: known from a first pass, or nullopt.
    ObjReader(std::string_view bytes, const std::string& name,
              std::optional<std::uint64_t> final_vertex_count)
        : m_scanner(bytes, '#'), m_name(name), m_final_vertex_count(final_vertex_count) {}

    Result<Mesh> read();
    // After read(): whether a face names a vertex the file never defines.
    bool has_dangling_reference() const { return m_max_forward > m_vertices_read; }
    std::uint64_t vertices_read() const { return m_vertices_read; }

  private:
    Status read_statement();
    Status read_vertex();
    Status read_vertex_extras();
    Status read_face();
    Status read_corner(std::uint32_t& vertex);
    Status resolve_index(std::int64_t index, std::uint32_t& vertex);
    Status skip_corner_references();

    // Element ordinals in messages count from 0 in every format; vertex indices are quoted as
    // the file writes them.
    std::string vertex_context() const {
        return "vertex " + std::to_string(m_mesh.positions.size() - 1);
    }
    std::string face_context() const { return "face " + std::to_string(m_mesh.face_count()); }
    Error face_error(ErrorCode code, std::string_view problem) {
        return element_error(code, m_scanner, m_name, face_context(), problem);
    }

    TextScanner m_scanner;
    const std::string& m_name;
    Mesh m_mesh;
    FaceRules m_rules;
    std::optional<std::uint64_t> m_final_vertex_count;
    std::uint64_t m_vertices_read = 0;
    std::uint64_t m_max_forward = 0;  // largest 1-based index beyond the vertices read so far
};

Result<Mesh> ObjReader::read() {
    while (m_scanner.skip_empty_lines()) {
        PMC_TRY(read_statement());
        m_scanner.next_line();
    }
    m_vertices_read = m_mesh.positions.size();
    return std::move(m_mesh);
}

Status ObjReader::read_statement() {
    const std::string_view keyword = m_scanner.read_token();
    if (keyword == "v")
        return read_vertex();
    if (keyword == "f")
        return read_face();
    if (contains(k_ignored_statements, keyword))
        return {};
    std::string quoted = "'";
    quoted.append(keyword.substr(0, 32)).append("'");
    if (contains(k_unsupported_statements, keyword)) {
        return line_error(ErrorCode::parse_error, m_name, m_scanner.line(),
                          "statement " + quoted +
                              " holds geometry pmc does not store (points, lines or "
                              "free-form); refusing rather than dropping it");
    }
    return line_error(ErrorCode::parse_error, m_name, m_scanner.line(),
                      "unknown statement " + quoted);
}

Status ObjReader::read_vertex() {
    static constexpr const char* k_axis[] = {"coordinate x", "coordinate y", "coordinate z"};
    if (m_mesh.positions.size() >= k_max_vertices) {
        return line_error(ErrorCode::limit_exceeded, m_name, m_scanner.line(),
                          "more vertices than pmc supports (2^32 - 1)");
    }
    Vec3d& p = m_mesh.positions.emplace_back();
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const Scan result = m_scanner.read_double(p[axis]);
        if (result != Scan::ok) {
            return scan_error(result, m_scanner, m_name, vertex_context(), k_axis[axis]);
        }
    }
    if (!is_finite(p)) {
        return element_error(ErrorCode::invalid_mesh, m_scanner, m_name, vertex_context(),
                             coordinate_problem(p));
    }
    if (m_scanner.at_line_end())
        return {};
    return read_vertex_extras();
}

// After x y z: w (one value, must be 1) or a colour (three values, ignored).
Status ObjReader::read_vertex_extras() {
    std::array<double, 3> extra{};
    int extras = 0;
    while (extras < 3 && !m_scanner.at_line_end()) {
        const Scan result = m_scanner.read_double(extra[static_cast<std::size_t>(extras)]);
        if (result != Scan::ok) {
            return trailing_error(m_scanner, m_name, vertex_context(), "the coordinates");
        }
        ++extras;
    }
    if (!m_scanner.at_line_end()) {
        return trailing_error(m_scanner, m_name, vertex_context(),
                              "the coordinates (expected x y z, x y z w or x y z r g b)");
    }
    if (extras == 2) {
        return element_error(ErrorCode::parse_error, m_scanner, m_name, vertex_context(),
                             "5 values; expected x y z, x y z w or x y z r g b");
    }
    if (extras == 1 && extra[0] != 1.0) {
        return element_error(ErrorCode::invalid_mesh, m_scanner, m_name, vertex_context(),
                             "homogeneous w must be 1 (pmc stores x y z exactly)");
    }
    return {};
}

Status ObjReader::read_face() {
    const std::size_t start = m_mesh.face_indices.size();
    while (!m_scanner.at_line_end()) {
        std::uint32_t vertex = 0;
        PMC_TRY(read_corner(vertex));
        if (m_mesh.face_indices.size() >= k_max_face_indices) {
            return face_error(ErrorCode::limit_exceeded,
                              "more face indices than pmc supports (2^32 - 1)");
        }
        m_mesh.face_indices.push_back(vertex);
    }
    const std::span<const std::uint32_t> face(m_mesh.face_indices.data() + start,
                                              m_mesh.face_indices.size() - start);
    const std::string problem = m_rules.problem(face, 1);
    if (!problem.empty())
        return face_error(ErrorCode::invalid_mesh, problem);
    m_mesh.face_offsets.push_back(static_cast<std::uint32_t>(m_mesh.face_indices.size()));
    return {};
}

// Reads "i", "i/t", "i//n", "i/t/n" or "i/"; only i is kept. `vertex` is 0-based.
Status ObjReader::read_corner(std::uint32_t& vertex) {
    std::int64_t index = 0;
    const Scan result = m_scanner.read_index(index);
    if (result == Scan::malformed) {
        return scan_error(result, m_scanner, m_name, face_context(), "a vertex index");
    }
    if (result == Scan::out_of_range) {
        return face_error(ErrorCode::invalid_mesh,
                          "vertex index " + m_scanner.quote_token() + " is out of range");
    }
    PMC_TRY(resolve_index(index, vertex));
    if (m_scanner.peek_char() == '/')
        return skip_corner_references();
    return {};
}

// 1-based or (negative) relative index as written -> 0-based vertex.
Status ObjReader::resolve_index(std::int64_t index, std::uint32_t& vertex) {
    const std::uint64_t count = m_mesh.positions.size();
    if (index == 0) {
        return face_error(ErrorCode::invalid_mesh,
                          "vertex index 0 is invalid (OBJ indices start at 1)");
    }
    if (index < 0) {
        const std::uint64_t back = static_cast<std::uint64_t>(-(index + 1)) + 1;
        if (back > count) {
            return face_error(ErrorCode::invalid_mesh,
                              "relative vertex index " + std::to_string(index) +
                                  " reaches before the first vertex (" + std::to_string(count) +
                                  " vertices so far)");
        }
        vertex = static_cast<std::uint32_t>(count - back);
        return {};
    }
    const auto zero_based = static_cast<std::uint64_t>(index) - 1;
    if (zero_based >= count) {
        const std::uint64_t limit = m_final_vertex_count.value_or(k_max_vertices);
        if (zero_based >= limit) {
            return face_error(
                ErrorCode::invalid_mesh,
                "vertex index " + std::to_string(index) + " is out of range (" +
                    std::to_string(limit) +
                    (m_final_vertex_count ? " vertices in the file)" : " vertices at most)"));
        }
        m_max_forward = std::max(m_max_forward, static_cast<std::uint64_t>(index));
    }
    vertex = static_cast<std::uint32_t>(zero_based);
    return {};
}

// After "i": "/t", "//n", "/t/n" or "/". The references must be integers but are not kept.
Status ObjReader::skip_corner_references() {
    for (int slash = 0; slash < 2 && m_scanner.peek_char() == '/'; ++slash) {
        m_scanner.advance();
        const char next = m_scanner.peek_char();
        if (next == '/' || next == ' ' || next == '\t' || next == '\n' || next == '\r' ||
            next == '\0' || next == '#') {
            continue;  // an empty reference
        }
        std::int64_t ignored = 0;
        const Scan result = m_scanner.read_index(ignored);
        if (result != Scan::ok) {
            return scan_error(result, m_scanner, m_name, face_context(),
                              "a texture or normal index", ErrorCode::parse_error);
        }
    }
    if (m_scanner.peek_char() == '/') {
        return face_error(ErrorCode::parse_error, "face corner has more than three parts");
    }
    return {};
}

}  // namespace

Result<Mesh> parse_obj(std::string_view bytes, const std::string& name) {
    ObjReader reader(bytes, name, std::nullopt);
    Result<Mesh> mesh = reader.read();
    if (!mesh.ok() || !reader.has_dangling_reference()) {
        return mesh;
    }
    ObjReader second_pass(bytes, name, reader.vertices_read());
    Result<Mesh> checked = second_pass.read();
    if (checked.ok()) {
        return file_error(ErrorCode::internal, name, "a dangling vertex index was not found again");
    }
    return checked;
}

std::string format_obj(const Mesh& mesh) {
    std::string out = "# pmc\n";
    for (const Vec3d& p : mesh.positions) {
        out += "v ";
        append_point_line(out, p);
    }
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        out += 'f';
        for (const std::uint32_t v : mesh.face(f)) {
            out += ' ';
            append_uint(out, std::uint64_t{v} + 1);
        }
        out += '\n';
    }
    return out;
}

}  // namespace pmc::io::detail

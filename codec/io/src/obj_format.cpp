// Wavefront OBJ: positions, polygon faces, polylines and points.
//
// Read: "v x y z" (also "v x y z w" with w = 1, and the common "v x y z r g b" whose colour is
// reported as not kept), "f" with corners "i", "i/t", "i//n", "i/t/n" (and "i/" as some writers
// emit), "l" (a polyline of two or more corners "i" or "i/t") and "p" (one or more points).
// Indices count from 1; negative indices are relative to the vertices read so far; 0 is an
// error. An element may name a vertex defined further down (checked once the file is read). A
// face has any number of corners (none included) and may repeat a vertex: kept as written.
// A backslash at a line's end continues the statement on the next line; '#' starts a comment.
// Texture coordinates, normals, the corners' texture and normal indices and the grouping and
// material statements (vt vn vp g o s usemtl mtllib, ...) are accepted and reported as not
// kept (not_kept_tally.hpp). Free-form geometry (curves, surfaces) is refused rather than
// dropped, and so is any unknown statement.

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coordinate_rules.hpp"
#include "formats.hpp"
#include "number_format.hpp"
#include "scan_errors.hpp"
#include "text_scanner.hpp"

namespace pmc::io::detail {

namespace {

// The statements read but not kept, with the words their not-kept item uses.
struct IgnoredStatement {
    std::string_view keyword;
    std::string_view what;
};

constexpr std::array<IgnoredStatement, 16> k_ignored_statements = {{
    {"vt", "OBJ texture coordinates"},
    {"vn", "OBJ normals"},
    {"vp", "OBJ parameter-space vertices"},
    {"g", "OBJ groups"},
    {"o", "OBJ object names"},
    {"s", "OBJ smoothing groups"},
    {"usemtl", "OBJ material assignments"},
    {"mtllib", "OBJ material libraries"},
    {"lod", "OBJ level-of-detail statements"},
    {"bevel", "OBJ render attributes"},
    {"c_interp", "OBJ render attributes"},
    {"d_interp", "OBJ render attributes"},
    {"shadow_obj", "OBJ shadow objects"},
    {"trace_obj", "OBJ ray-tracing objects"},
    {"maplib", "OBJ texture map libraries"},
    {"usemap", "OBJ texture map assignments"},
}};

constexpr std::array<std::string_view, 14> k_unsupported_statements = {
    "curv", "curv2", "surf", "cstype", "deg", "bmat", "step",
    "parm", "trim",  "hole", "scrv",   "sp",  "con",  "call"};

constexpr std::size_t k_not_found = k_ignored_statements.size();

std::size_t ignored_index(std::string_view keyword) {
    for (std::size_t i = 0; i < k_ignored_statements.size(); ++i) {
        if (k_ignored_statements[i].keyword == keyword)
            return i;
    }
    return k_not_found;
}

bool is_unsupported(std::string_view keyword) {
    return std::find(k_unsupported_statements.begin(), k_unsupported_statements.end(), keyword) !=
           k_unsupported_statements.end();
}

// Which element a statement builds, for messages ("face 7", "line 2", "point 0").
enum class ObjElement { face, line, point };

// An element may name a vertex defined further down. Such forward references cannot be checked
// until the end; rather than remembering each one (memory proportional to the file), the
// reader keeps their maximum, and when that turns out to be out of range the file is read a
// second time knowing the final vertex count, which finds the first offending line.
class ObjReader {
  public:
    // `final_vertex_count`: known from a first pass, or nullopt.
    ObjReader(std::string_view bytes, const std::string& name,
              std::optional<std::uint64_t> final_vertex_count)
        : m_scanner(bytes, '#', 1, LineContinuation::backslash),
          m_name(name),
          m_final_vertex_count(final_vertex_count) {}

    Result<Mesh> read();
    // After read(): whether an element names a vertex the file never defines.
    bool has_dangling_reference() const { return m_max_forward > m_vertices_read; }
    std::uint64_t vertices_read() const { return m_vertices_read; }
    // After a successful read(): what the file held that the mesh does not keep.
    void note_not_kept(NotKeptTally& not_kept) const;

  private:
    Status read_statement();
    Status read_vertex();
    Status read_vertex_extras();
    Status read_face();
    Status read_line();
    Status read_points();
    // Appends the corners of the rest of the line to `indices`; returns how many.
    Result<std::size_t> read_corners(std::vector<std::uint32_t>& indices);
    Status read_corner(std::uint32_t& vertex);
    Status resolve_index(std::int64_t index, std::uint32_t& vertex);
    Status skip_corner_references();

    // Element ordinals in messages count from 0 in every format; vertex indices are quoted as
    // the file writes them.
    std::string vertex_context() const {
        return "vertex " + std::to_string(m_mesh.positions.size() - 1);
    }
    std::string element_context() const;
    Error corner_error(ErrorCode code, std::string_view problem) {
        return element_error(code, m_scanner, m_name, element_context(), problem);
    }

    TextScanner m_scanner;
    const std::string& m_name;
    Mesh m_mesh;
    ObjElement m_element = ObjElement::face;
    std::optional<std::uint64_t> m_final_vertex_count;
    std::uint64_t m_vertices_read = 0;
    std::uint64_t m_max_forward = 0;  // largest 1-based index beyond the vertices read so far
    std::array<std::uint64_t, k_ignored_statements.size()> m_ignored{};  // lines of each
    std::uint64_t m_coloured_vertices = 0;
    std::uint64_t m_referencing_corners = 0;  // with a texture or normal index
};

Result<Mesh> ObjReader::read() {
    while (m_scanner.skip_empty_lines()) {
        PMC_TRY(read_statement());
        m_scanner.next_line();
    }
    m_vertices_read = m_mesh.positions.size();
    return std::move(m_mesh);
}

void ObjReader::note_not_kept(NotKeptTally& not_kept) const {
    not_kept.note("OBJ vertex colours", "v x y z r g b", m_coloured_vertices, CountUnit::vertices);
    for (std::size_t i = 0; i < k_ignored_statements.size(); ++i) {
        not_kept.note(k_ignored_statements[i].what, k_ignored_statements[i].keyword, m_ignored[i],
                      CountUnit::lines);
    }
    not_kept.note("OBJ texture and normal indices of corners", "f v/vt/vn", m_referencing_corners,
                  CountUnit::corners);
}

std::string ObjReader::element_context() const {
    switch (m_element) {
        case ObjElement::face:
            return "face " + std::to_string(m_mesh.face_count());
        case ObjElement::line:
            return "line " + std::to_string(m_mesh.line_count());
        case ObjElement::point:
            return "point " + std::to_string(m_mesh.point_indices.size());
    }
    return {};
}

Status ObjReader::read_statement() {
    const std::string_view keyword = m_scanner.read_token();
    if (keyword == "v")
        return read_vertex();
    if (keyword == "f")
        return read_face();
    if (keyword == "l")
        return read_line();
    if (keyword == "p")
        return read_points();
    if (const std::size_t ignored = ignored_index(keyword); ignored != k_not_found) {
        ++m_ignored[ignored];
        return {};
    }
    std::string quoted = "'";
    quoted.append(keyword.substr(0, 32)).append("'");
    if (is_unsupported(keyword)) {
        return line_error(ErrorCode::parse_error, m_name, m_scanner.line(),
                          "statement " + quoted +
                              " holds free-form geometry (curves or surfaces) pmc does not store; "
                              "refusing rather than dropping it");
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

// After x y z: w (one value, must be 1) or a colour (three values, not kept).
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
    if (extras == 3)
        ++m_coloured_vertices;
    return {};
}

Result<std::size_t> ObjReader::read_corners(std::vector<std::uint32_t>& indices) {
    const std::size_t start = indices.size();
    while (!m_scanner.at_line_end()) {
        std::uint32_t vertex = 0;
        PMC_TRY(read_corner(vertex));
        if (indices.size() >= k_max_face_indices) {
            return corner_error(ErrorCode::limit_exceeded,
                                "more indices than pmc supports (2^32 - 1)");
        }
        indices.push_back(vertex);
    }
    return indices.size() - start;
}

Status ObjReader::read_face() {
    m_element = ObjElement::face;
    PMC_TRY(read_corners(m_mesh.face_indices));
    m_mesh.face_offsets.push_back(static_cast<std::uint32_t>(m_mesh.face_indices.size()));
    return {};
}

Status ObjReader::read_line() {
    m_element = ObjElement::line;
    PMC_TRY_ASSIGN(const std::size_t corners, read_corners(m_mesh.line_indices));
    if (corners < 2) {
        return corner_error(ErrorCode::invalid_mesh,
                            "'l' names " + std::to_string(corners) +
                                " vertices; a line needs at least 2 (a single vertex is 'p')");
    }
    m_mesh.line_offsets.push_back(static_cast<std::uint32_t>(m_mesh.line_indices.size()));
    return {};
}

Status ObjReader::read_points() {
    m_element = ObjElement::point;
    PMC_TRY_ASSIGN(const std::size_t corners, read_corners(m_mesh.point_indices));
    if (corners == 0)
        return corner_error(ErrorCode::parse_error, "'p' names no vertex");
    return {};
}

// Reads "i", "i/t", "i//n", "i/t/n" or "i/"; only i is kept. `vertex` is 0-based.
Status ObjReader::read_corner(std::uint32_t& vertex) {
    std::int64_t index = 0;
    const Scan result = m_scanner.read_index(index);
    if (result == Scan::malformed) {
        return scan_error(result, m_scanner, m_name, element_context(), "a vertex index");
    }
    if (result == Scan::out_of_range) {
        return corner_error(ErrorCode::invalid_mesh,
                            "vertex index " + m_scanner.quote_token() + " is out of range");
    }
    PMC_TRY(resolve_index(index, vertex));
    if (m_scanner.peek_char() != '/')
        return {};
    ++m_referencing_corners;
    return skip_corner_references();
}

// 1-based or (negative) relative index as written -> 0-based vertex.
Status ObjReader::resolve_index(std::int64_t index, std::uint32_t& vertex) {
    const std::uint64_t count = m_mesh.positions.size();
    if (index == 0) {
        return corner_error(ErrorCode::invalid_mesh,
                            "vertex index 0 is invalid (OBJ indices start at 1)");
    }
    if (index < 0) {
        const std::uint64_t back = static_cast<std::uint64_t>(-(index + 1)) + 1;
        if (back > count) {
            return corner_error(ErrorCode::invalid_mesh,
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
            return corner_error(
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
            return scan_error(result, m_scanner, m_name, element_context(),
                              "a texture or normal index", ErrorCode::parse_error);
        }
    }
    if (m_scanner.peek_char() == '/') {
        return corner_error(ErrorCode::parse_error, "face corner has more than three parts");
    }
    return {};
}

}  // namespace

Result<Mesh> parse_obj(std::string_view bytes, const std::string& name, NotKeptTally& not_kept) {
    ObjReader reader(bytes, name, std::nullopt);
    Result<Mesh> mesh = reader.read();
    if (!mesh.ok())
        return mesh;
    if (!reader.has_dangling_reference()) {
        reader.note_not_kept(not_kept);
        return mesh;
    }
    ObjReader second_pass(bytes, name, reader.vertices_read());
    Result<Mesh> checked = second_pass.read();
    if (checked.ok()) {
        return file_error(ErrorCode::internal, name, "a dangling vertex index was not found again");
    }
    return checked;
}

namespace {

// One statement of 1-based vertex numbers: "f 1 2 3", "l 4 5".
void append_element(std::string& out, char keyword, std::span<const std::uint32_t> vertices) {
    out += keyword;
    for (const std::uint32_t v : vertices) {
        out += ' ';
        append_uint(out, std::uint64_t{v} + 1);
    }
    out += '\n';
}

}  // namespace

std::string format_obj(const Mesh& mesh) {
    std::string out = "# pmc\n";
    for (const Vec3d& p : mesh.positions) {
        out += "v ";
        append_point_line(out, p);
    }
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
        append_element(out, 'f', mesh.face(f));
    for (std::size_t l = 0; l < mesh.line_count(); ++l)
        append_element(out, 'l', mesh.line(l));
    for (const std::uint32_t v : mesh.point_indices) {
        out += "p ";
        append_uint(out, std::uint64_t{v} + 1);
        out += '\n';
    }
    return out;
}

}  // namespace pmc::io::detail

// Wavefront OBJ: positions, polygon faces, polylines and points.
//
// Read: "v x y z" (also "v x y z w" with w = 1, and the common "v x y z r g b"), "vt u [v [w]]",
// "vn x y z", "f" with corners "i", "i/t", "i//n", "i/t/n" (and "i/" as some writers emit), "l"
// (a polyline of two or more corners "i" or "i/t") and "p" (one or more points).
// Indices count from 1; negative indices are relative to the vertices read so far; 0 is an
// error. An element may name a vertex defined further down (checked once the file is read). A
// face has any number of corners (none included) and may repeat a vertex: kept as written.
// A backslash at a line's end continues the statement on the next line; '#' starts a comment.
// Texture coordinates, normals, vertex colours, usemtl g o s and mtllib become attributes and
// metadata (obj_attributes.hpp); texture and normal indices are checked like vertex indices
// (a table row defined further down is checked once the file is read). vp, the other render
// statements and the texture indices of lines are accepted and reported as not kept
// (not_kept_tally.hpp). Free-form geometry (curves, surfaces) is refused rather than
// dropped, and so is any unknown statement.

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "attribute_rules.hpp"
#include "coordinate_rules.hpp"
#include "formats.hpp"
#include "number_format.hpp"
#include "obj_attributes.hpp"
#include "scan_errors.hpp"
#include "text_scanner.hpp"

namespace pmc::io::detail {

namespace {

// The statements read but not kept, with the words their not-kept item uses.
struct IgnoredStatement {
    std::string_view keyword;
    std::string_view what;
};

constexpr std::array<IgnoredStatement, 9> k_ignored_statements = {{
    {"vp", "OBJ parameter-space vertices"},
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

// A corner as read: its vertex (0-based) and its vt and vn rows, or k_no_row.
struct ObjCorner {
    std::uint32_t vertex = 0;
    std::uint32_t texcoord = MeshAttribute::k_no_row;
    std::uint32_t normal = MeshAttribute::k_no_row;
};

// A vt or vn table's references beyond its rows read so far: the largest, and where it was,
// checked against the table's final size once the file is read.
struct ForwardReference {
    const char* what;   // "texture index", "normal index"
    const char* table;  // "vt", "vn"
    std::uint64_t max = 0;
    std::uint64_t line = 0;
    std::string context;
};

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

    // Notes what the mesh does not keep in `not_kept` (worth reading only when read() succeeds).
    Result<Mesh> read(NotKeptTally& not_kept);
    // After read(): whether an element names a vertex the file never defines.
    bool has_dangling_reference() const { return m_max_forward > m_vertices_read; }
    std::uint64_t vertices_read() const { return m_vertices_read; }

  private:
    void note_not_kept(NotKeptTally& not_kept) const;
    Status read_statement();
    Status read_vertex();
    Status read_vertex_extras();
    Status read_texcoord();
    Status read_normal();
    Status check_forward(const ForwardReference& reference, std::uint64_t rows) const;
    Status read_face();
    Status read_line();
    Status read_points();
    // Appends the corners of the rest of the line to `indices`; returns how many.
    Result<std::size_t> read_corners(std::vector<std::uint32_t>& indices);
    Status read_corner(ObjCorner& corner);
    Status resolve_index(std::int64_t index, std::uint32_t& vertex);
    Status read_corner_references(ObjCorner& corner);
    Status resolve_reference(std::int64_t index, std::uint64_t rows, ForwardReference& forward,
                             std::uint32_t& row);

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
    std::uint64_t m_referencing_corners = 0;  // of lines and points, with a texture index
    ObjAttributes m_attributes;
    ForwardReference m_forward_texcoord{"texture index", "vt", 0, 0, {}};
    ForwardReference m_forward_normal{"normal index", "vn", 0, 0, {}};
};

Result<Mesh> ObjReader::read(NotKeptTally& not_kept) {
    while (m_scanner.skip_empty_lines()) {
        PMC_TRY(read_statement());
        m_scanner.next_line();
    }
    m_vertices_read = m_mesh.positions.size();
    PMC_TRY(check_forward(m_forward_texcoord, m_attributes.texcoord_count()));
    PMC_TRY(check_forward(m_forward_normal, m_attributes.normal_count()));
    m_attributes.finish(m_mesh, not_kept);
    note_not_kept(not_kept);
    return std::move(m_mesh);
}

// A file without any vt (vn) line whose corners name some is a known exporter habit: those
// references are reported as not kept (obj_attributes.hpp), not refused.
Status ObjReader::check_forward(const ForwardReference& reference, std::uint64_t rows) const {
    if (reference.max <= rows || rows == 0)
        return {};
    return line_error(ErrorCode::invalid_mesh, m_name, reference.line,
                      reference.context + ": " + reference.what + " " +
                          std::to_string(reference.max) + " is out of range (" +
                          std::to_string(rows) + " " + reference.table + " lines in the file)");
}

void ObjReader::note_not_kept(NotKeptTally& not_kept) const {
    for (std::size_t i = 0; i < k_ignored_statements.size(); ++i) {
        not_kept.note(k_ignored_statements[i].what, k_ignored_statements[i].keyword, m_ignored[i],
                      CountUnit::lines);
    }
    not_kept.note("OBJ texture indices of lines and points", "l v/vt", m_referencing_corners,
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
    if (keyword == "vt")
        return read_texcoord();
    if (keyword == "vn")
        return read_normal();
    if (const std::optional<ObjLabel> label = obj_label_of(keyword)) {
        m_attributes.add_label_statement(*label, m_scanner.read_rest_of_line());
        return {};
    }
    if (keyword == "mtllib") {
        m_attributes.add_metadata(keyword, m_scanner.read_rest_of_line());
        return {};
    }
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
    if (extras == 3) {
        static constexpr const char* k_what[] = {"colour r", "colour g", "colour b"};
        for (std::size_t c = 0; c < 3; ++c) {
            extra[c] = held_value(extra[c], ScalarType::f32);
            if (const std::string problem = value_problem(k_what[c], extra[c]); !problem.empty())
                return element_error(ErrorCode::invalid_mesh, m_scanner, m_name, vertex_context(),
                                     problem);
        }
        m_attributes.add_vertex_colour(extra);
    }
    return {};
}

// "vt u [v [w]]": a row of the texture coordinate table, missing components 0.
Status ObjReader::read_texcoord() {
    static constexpr const char* k_what[] = {"u", "v", "w"};
    const std::string context =
        "texture coordinate " + std::to_string(m_attributes.texcoord_count());
    std::array<double, 3> uvw{};
    int count = 0;
    while (count < 3 && !m_scanner.at_line_end()) {
        const auto c = static_cast<std::size_t>(count);
        const Scan result = m_scanner.read_double(uvw[c]);
        if (result != Scan::ok)
            return scan_error(result, m_scanner, m_name, context, k_what[c]);
        uvw[c] = held_value(uvw[c], ScalarType::f32);
        if (const std::string problem = value_problem(k_what[c], uvw[c]); !problem.empty())
            return element_error(ErrorCode::invalid_mesh, m_scanner, m_name, context, problem);
        ++count;
    }
    if (count == 0)
        return element_error(ErrorCode::parse_error, m_scanner, m_name, context,
                             "expected u [v [w]]");
    if (!m_scanner.at_line_end())
        return trailing_error(m_scanner, m_name, context, "u v w");
    m_attributes.add_texcoord(uvw, count);
    return {};
}

// "vn x y z": a row of the normal table.
Status ObjReader::read_normal() {
    static constexpr const char* k_what[] = {"x", "y", "z"};
    const std::string context = "normal " + std::to_string(m_attributes.normal_count());
    Vec3d normal{};
    for (std::size_t c = 0; c < 3; ++c) {
        const Scan result = m_scanner.read_double(normal[c]);
        if (result != Scan::ok)
            return scan_error(result, m_scanner, m_name, context, k_what[c]);
        normal[c] = held_value(normal[c], ScalarType::f32);
        if (const std::string problem = value_problem(k_what[c], normal[c]); !problem.empty())
            return element_error(ErrorCode::invalid_mesh, m_scanner, m_name, context, problem);
    }
    if (!m_scanner.at_line_end())
        return trailing_error(m_scanner, m_name, context, "x y z");
    m_attributes.add_normal(normal);
    return {};
}

Result<std::size_t> ObjReader::read_corners(std::vector<std::uint32_t>& indices) {
    const std::size_t start = indices.size();
    while (!m_scanner.at_line_end()) {
        ObjCorner corner;
        PMC_TRY(read_corner(corner));
        if (indices.size() >= k_max_face_indices) {
            return corner_error(ErrorCode::limit_exceeded,
                                "more indices than pmc supports (2^32 - 1)");
        }
        if (m_element == ObjElement::face) {
            m_attributes.add_corner(indices.size(), corner.texcoord, corner.normal);
        } else if (corner.texcoord != MeshAttribute::k_no_row ||
                   corner.normal != MeshAttribute::k_no_row) {
            ++m_referencing_corners;
        }
        indices.push_back(corner.vertex);
    }
    return indices.size() - start;
}

Status ObjReader::read_face() {
    m_element = ObjElement::face;
    PMC_TRY(read_corners(m_mesh.face_indices));
    m_mesh.face_offsets.push_back(static_cast<std::uint32_t>(m_mesh.face_indices.size()));
    m_attributes.end_face(m_mesh.face_count() - 1);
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

// Reads "i", "i/t", "i//n", "i/t/n" or "i/", 1-based or relative, into 0-based rows.
Status ObjReader::read_corner(ObjCorner& corner) {
    std::int64_t index = 0;
    const Scan result = m_scanner.read_index(index);
    if (result == Scan::malformed) {
        return scan_error(result, m_scanner, m_name, element_context(), "a vertex index");
    }
    if (result == Scan::out_of_range) {
        return corner_error(ErrorCode::invalid_mesh,
                            "vertex index " + m_scanner.quote_token() + " is out of range");
    }
    PMC_TRY(resolve_index(index, corner.vertex));
    if (m_scanner.peek_char() != '/')
        return {};
    return read_corner_references(corner);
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

// A vt or vn index as written -> 0-based row. Rows defined further down are allowed and checked
// at the end (check_forward).
Status ObjReader::resolve_reference(std::int64_t index, std::uint64_t rows,
                                    ForwardReference& forward, std::uint32_t& row) {
    if (index == 0) {
        return corner_error(ErrorCode::invalid_mesh,
                            std::string(forward.what) + " 0 is invalid (OBJ indices start at 1)");
    }
    if (index < 0) {
        const std::uint64_t back = static_cast<std::uint64_t>(-(index + 1)) + 1;
        if (back > rows) {
            return corner_error(ErrorCode::invalid_mesh,
                                "relative " + std::string(forward.what) + " " +
                                    std::to_string(index) + " reaches before the first " +
                                    forward.table + " (" + std::to_string(rows) + " so far)");
        }
        row = static_cast<std::uint32_t>(rows - back);
        return {};
    }
    const auto zero_based = static_cast<std::uint64_t>(index) - 1;
    if (zero_based >= k_max_vertices) {
        return corner_error(ErrorCode::invalid_mesh, std::string(forward.what) + " " +
                                                         std::to_string(index) +
                                                         " is out of range (2^32 - 1 at most)");
    }
    if (zero_based >= rows && static_cast<std::uint64_t>(index) > forward.max) {
        forward.max = static_cast<std::uint64_t>(index);
        forward.line = m_scanner.line();
        forward.context = element_context();
    }
    row = static_cast<std::uint32_t>(zero_based);
    return {};
}

// After "i": "/t", "//n", "/t/n" or "/".
Status ObjReader::read_corner_references(ObjCorner& corner) {
    for (int slash = 0; slash < 2 && m_scanner.peek_char() == '/'; ++slash) {
        m_scanner.advance();
        const char next = m_scanner.peek_char();
        if (next == '/' || next == ' ' || next == '\t' || next == '\n' || next == '\r' ||
            next == '\0' || next == '#') {
            continue;  // an empty reference
        }
        std::int64_t index = 0;
        const Scan result = m_scanner.read_index(index);
        if (result != Scan::ok) {
            return scan_error(result, m_scanner, m_name, element_context(),
                              slash == 0 ? "a texture index" : "a normal index",
                              ErrorCode::parse_error);
        }
        if (slash == 0) {
            PMC_TRY(resolve_reference(index, m_attributes.texcoord_count(), m_forward_texcoord,
                                      corner.texcoord));
        } else {
            PMC_TRY(resolve_reference(index, m_attributes.normal_count(), m_forward_normal,
                                      corner.normal));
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
    NotKeptTally first_not_kept;
    Result<Mesh> mesh = reader.read(first_not_kept);
    if (!mesh.ok())
        return mesh;
    if (!reader.has_dangling_reference()) {
        not_kept = std::move(first_not_kept);
        return mesh;
    }
    ObjReader second_pass(bytes, name, reader.vertices_read());
    NotKeptTally ignored;
    Result<Mesh> checked = second_pass.read(ignored);
    if (checked.ok()) {
        return file_error(ErrorCode::internal, name, "a dangling vertex index was not found again");
    }
    return checked;
}

}  // namespace pmc::io::detail

// OFF (Geomview's Object File Format), read strictly and written plainly.
//
// Accepted: an optional keyword line "[ST][C][N][4][n]OFF" (OFF, COFF, NOFF, CNOFF, STOFF, ...;
// the counts may follow it on the same line), '#' comments anywhere (also at a line's end), the
// counts line "V F [E]" (E, the edge count, is ignored: real files put anything there), then one
// vertex per line and one face per line. A face has any number of vertices (0, 1 and 2
// included) and may repeat one: kept as the file says. The per-vertex extras the keyword
// announces (normals, colours, texture coordinates) are checked to be numbers and reported as
// not kept; so are the 0 to 4 colour values a face line may end with. "4OFF" adds a homogeneous
// w, which must be 1 (anything else would change the positions), and "nOFF" is accepted only
// for dimension 3. Binary OFF is refused. OFF holds no lines or points: not_written_off names
// them when a mesh with some is written.

#include <string>
#include <string_view>

#include "coordinate_rules.hpp"
#include "formats.hpp"
#include "number_format.hpp"
#include "scan_errors.hpp"
#include "text_scanner.hpp"

namespace pmc::io::detail {

namespace {

struct OffLayout {
    std::uint64_t vertex_count = 0;
    std::uint64_t face_count = 0;
    bool homogeneous = false;   // "4": x y z w
    int min_vertex_extras = 0;  // numbers after the coordinates, ignored
    int max_vertex_extras = 0;
    bool dimension_follows = false;  // "n": the dimension comes before the counts
    // What the extras hold, for the not-kept report.
    bool texture_coordinates = false;  // "ST"
    bool colours = false;              // "C"
    bool normals = false;              // "N"
};

constexpr int k_max_face_colour_values = 4;
// The fewest bytes a record can take. Only absurd counts should fail before the body is read
// (so that a short file gets the precise message naming the line where it goes wrong), hence
// the face minimum is that of a (bad) face "0\n", not of a triangle.
constexpr std::size_t k_min_vertex_bytes = 6;  // "0 0 0\n"
constexpr std::size_t k_min_face_bytes = 2;    // "0\n"

// Parses the keyword's prefixes in Geomview's order: ST, C, N, 4, n.
bool parse_keyword(std::string_view token, OffLayout& layout) {
    if (token.size() < 3 || token.substr(token.size() - 3) != "OFF")
        return false;
    std::string_view prefix = token.substr(0, token.size() - 3);
    auto take = [&prefix](std::string_view part) {
        if (prefix.substr(0, part.size()) != part)
            return false;
        prefix.remove_prefix(part.size());
        return true;
    };
    if (take("ST")) {
        layout.texture_coordinates = true;
        layout.min_vertex_extras += 2;
        layout.max_vertex_extras += 2;
    }
    if (take("C")) {  // RGB or RGBA
        layout.colours = true;
        layout.min_vertex_extras += 3;
        layout.max_vertex_extras += 4;
    }
    if (take("N")) {
        layout.normals = true;
        layout.min_vertex_extras += 3;
        layout.max_vertex_extras += 3;
    }
    layout.homogeneous = take("4");
    layout.dimension_follows = take("n");
    return prefix.empty();
}

Status read_count(TextScanner& scanner, const std::string& name, std::string_view what,
                  std::uint64_t& count) {
    const Scan result = scanner.read_integer(count);
    if (result != Scan::ok) {
        return scan_error(result, scanner, name, "header", what, ErrorCode::parse_error);
    }
    return {};
}

Status read_dimension(TextScanner& scanner, const std::string& name) {
    if (!scanner.skip_empty_lines()) {
        return line_error(ErrorCode::parse_error, name, scanner.line(),
                          "header: file ends before the nOFF dimension");
    }
    std::uint64_t dimension = 0;
    PMC_TRY(read_count(scanner, name, "the nOFF dimension", dimension));
    if (dimension != 3) {
        return line_error(
            ErrorCode::parse_error, name, scanner.line(),
            "header: nOFF dimension " + std::to_string(dimension) + " is not supported (only 3)");
    }
    if (!scanner.at_line_end())
        return trailing_error(scanner, name, "header", "the dimension");
    scanner.next_line();
    return {};
}

// `following`: the bytes of the file after the counts line (all of them, not only those read
// so far).
Status check_counts_fit(const std::string& name, const OffLayout& layout, std::uint64_t counts_line,
                        std::uint64_t following) {
    // A hostile header may claim 10^15 vertices; refuse it before anything is reserved.
    const std::uint64_t available = following + 1;  // last newline optional
    const bool fits =
        layout.vertex_count <= available / k_min_vertex_bytes &&
        layout.face_count <= available / k_min_face_bytes &&
        layout.vertex_count * k_min_vertex_bytes + layout.face_count * k_min_face_bytes <=
            available;
    if (!fits) {
        return line_error(ErrorCode::parse_error, name, counts_line,
                          "header declares " + std::to_string(layout.vertex_count) +
                              " vertices and " + std::to_string(layout.face_count) +
                              " faces, but only " + std::to_string(following) +
                              " bytes follow (truncated file or wrong counts)");
    }
    if (layout.vertex_count > k_max_vertices) {
        return line_error(ErrorCode::limit_exceeded, name, counts_line,
                          "header declares more vertices than pmc supports (2^32 - 1)");
    }
    return {};
}

// The keyword, dimension and counts lines, up to the first vertex; `counts_line` receives the
// line of the counts, for messages.
Result<OffLayout> read_layout(TextScanner& scanner, const std::string& name,
                              std::uint64_t& counts_line) {
    OffLayout layout;
    if (!scanner.skip_empty_lines()) {
        return file_error(ErrorCode::parse_error, name, "file is empty (no OFF header)");
    }
    const std::string_view first = scanner.peek_token();
    const bool has_keyword = parse_keyword(first, layout);
    if (has_keyword) {
        scanner.read_token();
        if (scanner.peek_token() == "BINARY") {
            return line_error(ErrorCode::parse_error, name, scanner.line(),
                              "header: binary OFF is not supported");
        }
        if (scanner.at_line_end())
            scanner.next_line();
        if (layout.dimension_follows)
            PMC_TRY(read_dimension(scanner, name));
        if (!scanner.skip_empty_lines()) {
            return line_error(ErrorCode::parse_error, name, scanner.line(),
                              "header: file ends before the counts line");
        }
    } else if (first.empty() || first[0] < '0' || first[0] > '9') {
        return line_error(
            ErrorCode::parse_error, name, scanner.line(),
            "header: expected \"OFF\" or the counts line, found " + scanner.quote_token());
    }
    counts_line = scanner.line();
    PMC_TRY(read_count(scanner, name, "the vertex count", layout.vertex_count));
    PMC_TRY(read_count(scanner, name, "the face count", layout.face_count));
    if (!scanner.at_line_end()) {
        std::uint64_t edges = 0;
        PMC_TRY(read_count(scanner, name, "the edge count", edges));
    }
    if (!scanner.at_line_end())
        return trailing_error(scanner, name, "header", "the counts");
    scanner.next_line();
    return layout;
}

Result<OffLayout> read_header(TextScanner& scanner, const std::string& name) {
    std::uint64_t counts_line = 0;
    PMC_TRY_ASSIGN(const OffLayout layout, read_layout(scanner, name, counts_line));
    PMC_TRY(check_counts_fit(name, layout, counts_line, scanner.remaining_bytes()));
    return layout;
}

Status read_vertex_extras(TextScanner& scanner, const std::string& name, const OffLayout& layout,
                          const std::string& context) {
    int extras = 0;
    double ignored = 0.0;
    while (extras < layout.max_vertex_extras && !scanner.at_line_end()) {
        const Scan result = scanner.read_double(ignored);
        // Extras are ignored, so their magnitude does not matter, only that they are numbers.
        if (result != Scan::ok && result != Scan::out_of_range) {
            return scan_error(result, scanner, name, context, "a number");
        }
        if (result == Scan::out_of_range)
            scanner.read_token();
        ++extras;
    }
    if (!scanner.at_line_end()) {
        return trailing_error(scanner, name, context, "the vertex values the keyword declares");
    }
    if (extras < layout.min_vertex_extras) {
        return element_error(ErrorCode::parse_error, scanner, name, context,
                             "expected " + std::to_string(layout.min_vertex_extras) +
                                 " values after the coordinates, found " + std::to_string(extras));
    }
    return {};
}

Status read_vertex(TextScanner& scanner, const std::string& name, const OffLayout& layout,
                   std::uint64_t index, Mesh& mesh) {
    static constexpr const char* k_axis[] = {"coordinate x", "coordinate y", "coordinate z"};
    Vec3d& p = mesh.positions.emplace_back();
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const Scan result = scanner.read_double(p[axis]);
        if (result != Scan::ok) {
            return scan_error(result, scanner, name, "vertex " + std::to_string(index),
                              k_axis[axis]);
        }
    }
    if (!is_finite(p)) {
        return element_error(ErrorCode::invalid_mesh, scanner, name,
                             "vertex " + std::to_string(index), coordinate_problem(p));
    }
    if (layout.homogeneous) {
        double w = 0.0;
        const Scan result = scanner.read_double(w);
        if (result != Scan::ok) {
            return scan_error(result, scanner, name, "vertex " + std::to_string(index),
                              "coordinate w");
        }
        if (w != 1.0) {
            return element_error(ErrorCode::invalid_mesh, scanner, name,
                                 "vertex " + std::to_string(index),
                                 "homogeneous w must be 1 (pmc stores x y z exactly)");
        }
    }
    if (layout.max_vertex_extras == 0) {
        if (!scanner.at_line_end()) {
            return trailing_error(scanner, name, "vertex " + std::to_string(index),
                                  "the coordinates (is the header's vertex count right?)");
        }
        return {};
    }
    return read_vertex_extras(scanner, name, layout, "vertex " + std::to_string(index));
}

Status read_face_colour(TextScanner& scanner, const std::string& name, const std::string& context) {
    double ignored = 0.0;
    for (int i = 0; i < k_max_face_colour_values && !scanner.at_line_end(); ++i) {
        const Scan result = scanner.read_double(ignored);
        if (result == Scan::missing || result == Scan::malformed) {
            return trailing_error(scanner, name, context, "the vertex indices");
        }
        if (result == Scan::out_of_range)
            scanner.read_token();
    }
    if (!scanner.at_line_end()) {
        return trailing_error(scanner, name, context, "the vertex indices and colour");
    }
    return {};
}

// `coloured` counts the faces whose line ends with a colour.
Status read_face(TextScanner& scanner, const std::string& name, std::uint64_t index, Mesh& mesh,
                 std::uint64_t& coloured) {
    // Built only on error: this function runs once per face.
    const auto context = [index] { return "face " + std::to_string(index); };
    std::uint64_t degree = 0;
    const Scan degree_result = scanner.read_integer(degree);
    if (degree_result != Scan::ok) {
        return scan_error(degree_result, scanner, name, context(), "the face's vertex count");
    }
    const std::uint64_t vertex_count = mesh.positions.size();
    for (std::uint64_t i = 0; i < degree; ++i) {
        std::int64_t vertex = 0;  // signed, so "-1" reads as out of range, not as garbage
        const Scan result = scanner.read_integer(vertex);
        if (result == Scan::missing) {
            return element_error(ErrorCode::parse_error, scanner, name, context(),
                                 "expected " + std::to_string(degree) + " vertex indices, found " +
                                     std::to_string(i));
        }
        if (result == Scan::malformed) {
            return scan_error(result, scanner, name, context(), "a vertex index");
        }
        if (result == Scan::out_of_range || vertex < 0 ||
            static_cast<std::uint64_t>(vertex) >= vertex_count) {
            const std::string shown =
                result == Scan::out_of_range ? scanner.quote_token() : std::to_string(vertex);
            return element_error(ErrorCode::invalid_mesh, scanner, name, context(),
                                 "vertex index " + shown + " is out of range (" +
                                     std::to_string(vertex_count) + " vertices)");
        }
        if (mesh.face_indices.size() >= k_max_face_indices) {
            return element_error(ErrorCode::limit_exceeded, scanner, name, context(),
                                 "more face indices than pmc supports (2^32 - 1)");
        }
        mesh.face_indices.push_back(static_cast<std::uint32_t>(vertex));
    }
    mesh.face_offsets.push_back(static_cast<std::uint32_t>(mesh.face_indices.size()));
    if (scanner.at_line_end())
        return {};
    ++coloured;
    return read_face_colour(scanner, name, context());
}

void note_vertex_extras(const OffLayout& layout, NotKeptTally& not_kept) {
    const std::uint64_t count = layout.vertex_count;
    if (layout.normals)
        not_kept.note("OFF vertex normals", "N", count, CountUnit::vertices);
    if (layout.colours)
        not_kept.note("OFF vertex colours", "C", count, CountUnit::vertices);
    if (layout.texture_coordinates)
        not_kept.note("OFF texture coordinates", "ST", count, CountUnit::vertices);
}

Status read_body(TextScanner& scanner, const std::string& name, const OffLayout& layout, Mesh& mesh,
                 NotKeptTally& not_kept) {
    for (std::uint64_t v = 0; v < layout.vertex_count; ++v) {
        if (!scanner.skip_empty_lines()) {
            return line_error(ErrorCode::parse_error, name, scanner.line(),
                              "file ends after " + std::to_string(v) + " of the " +
                                  std::to_string(layout.vertex_count) +
                                  " vertices the header declares");
        }
        PMC_TRY(read_vertex(scanner, name, layout, v, mesh));
        scanner.next_line();
    }
    note_vertex_extras(layout, not_kept);
    std::uint64_t coloured = 0;
    for (std::uint64_t f = 0; f < layout.face_count; ++f) {
        if (!scanner.skip_empty_lines()) {
            return line_error(ErrorCode::parse_error, name, scanner.line(),
                              "file ends after " + std::to_string(f) + " of the " +
                                  std::to_string(layout.face_count) + " faces the header declares");
        }
        PMC_TRY(read_face(scanner, name, f, mesh, coloured));
        scanner.next_line();
    }
    not_kept.note("OFF face colours", "", coloured, CountUnit::faces);
    if (scanner.skip_empty_lines()) {
        return line_error(ErrorCode::parse_error, name, scanner.line(),
                          "unexpected " + scanner.quote_token() + " after the " +
                              std::to_string(layout.face_count) +
                              " faces the header declares (more records than declared?)");
    }
    return {};
}

}  // namespace

Result<Mesh> parse_off(std::string_view bytes, const std::string& name, NotKeptTally& not_kept) {
    TextScanner scanner(bytes, '#');
    PMC_TRY_ASSIGN(const OffLayout layout, read_header(scanner, name));
    Mesh mesh;
    // check_counts_fit bounded both counts by the bytes that follow.
    mesh.positions.reserve(layout.vertex_count);
    mesh.face_offsets.reserve(layout.face_count + 1);
    mesh.face_indices.reserve(bounded_reserve(layout.face_count * 3, scanner.remaining_bytes(), 2));
    PMC_TRY(read_body(scanner, name, layout, mesh, not_kept));
    return mesh;
}

Status check_off_head(std::string_view head, std::uint64_t file_size, const std::string& name) {
    TextScanner scanner(head, '#');
    std::uint64_t counts_line = 0;
    const Result<OffLayout> layout = read_layout(scanner, name, counts_line);
    const bool whole_file = head.size() == file_size;
    if (!layout.ok())
        return whole_file ? Status(layout.error()) : Status{};
    if (!whole_file && scanner.remaining_bytes() == 0)
        return {};  // the counts line may go on past the head
    const std::uint64_t counts_end = head.size() - scanner.remaining_bytes();
    return check_counts_fit(name, *layout, counts_line, file_size - counts_end);
}

std::string format_off(const Mesh& mesh) {
    std::string out = "OFF\n";
    append_uint(out, mesh.vertex_count());
    out += ' ';
    append_uint(out, mesh.face_count());
    out += " 0\n";
    append_ascii_body(out, mesh);
    return out;
}

NotKept not_written_off(const Mesh& mesh) {
    NotKept dropped;
    if (mesh.line_count() != 0) {
        dropped.push_back("OFF cannot hold lines (" + grouped_count(mesh.line_count()) +
                          (mesh.line_count() == 1 ? " line" : " lines") + " dropped)");
    }
    if (!mesh.point_indices.empty()) {
        dropped.push_back("OFF cannot hold points (" + grouped_count(mesh.point_indices.size()) +
                          (mesh.point_indices.size() == 1 ? " point" : " points") + " dropped)");
    }
    return dropped;
}

}  // namespace pmc::io::detail

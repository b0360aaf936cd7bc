// OFF (Geomview's Object File Format), read strictly and written plainly.
//
// Accepted: an optional keyword line "[ST][C][N][4][n]OFF" (OFF, COFF, NOFF, CNOFF, STOFF, ...;
// the counts may follow it on the same line), '#' comments anywhere (also at a line's end), the
// counts line "V F [E]" (E, the edge count, is ignored: real files put anything there), then one
// vertex per line and one face per line. A face has any number of vertices (0, 1 and 2
// included) and may repeat one: kept as the file says. The per-vertex extras the keyword
// announces are attributes, in Geomview's order after x y z [w]: normal (N, 3 values), colour
// (C, 3 or 4 values, as many on every vertex), texture coordinates (ST, 2 values). A face line
// may end with 0 to 4 colour values: when every face has 3, or every face 4, they are the face
// attribute "colour", else they are reported as not kept. Colours whose values are all integers
// 0..255 are u8, others f32; normals and texture coordinates f32. Every kept value is finite.
// "4OFF" adds a homogeneous w, which must be 1 (anything else would change the positions), and
// "nOFF" is accepted only for dimension 3. Binary OFF is refused. OFF holds no lines or points:
// not_written_off names them when a mesh with some is written.

#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "attribute_rules.hpp"
#include "coordinate_rules.hpp"
#include "formats.hpp"
#include "number_format.hpp"
#include "scan_errors.hpp"
#include "text_scanner.hpp"

namespace pmc::io::detail {

namespace {

// The attribute values as read: 3 normal values, `colour_components` colour values and 2
// texture coordinates per vertex; the face colours' values and how many each face had.
struct OffValues {
    std::vector<double> normals;
    std::vector<double> colours;
    std::vector<double> texcoords;
    int colour_components = 0;  // 0 until the first vertex says
    std::vector<double> face_colours;
    int face_colour_components = -1;  // -1 before the first face; -2 once faces disagree
};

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

// Splits a vertex's extras into normal, colour and texture coordinates (Geomview's order).
void keep_vertex_extras(const OffLayout& layout, const double* extras, int count,
                        OffValues& values) {
    const int colour = count - (layout.normals ? 3 : 0) - (layout.texture_coordinates ? 2 : 0);
    if (layout.colours) {
        if (values.colour_components == 0)
            values.colour_components = colour;
        if (colour != values.colour_components)
            values.colour_components = -1;  // 3 here, 4 there: reported as not kept
    }
    const double* next = extras;
    const auto take = [&next](std::vector<double>& into, int n) {
        into.insert(into.end(), next, next + n);
        next += n;
    };
    if (layout.normals)
        take(values.normals, 3);
    if (layout.colours)
        take(values.colours, colour);  // discarded unless every vertex has as many
    if (layout.texture_coordinates)
        take(values.texcoords, 2);
}

Status read_vertex_extras(TextScanner& scanner, const std::string& name, const OffLayout& layout,
                          const std::string& context, OffValues& values) {
    int extras = 0;
    std::array<double, 9> read{};
    while (extras < layout.max_vertex_extras && !scanner.at_line_end()) {
        double& value = read[static_cast<std::size_t>(extras)];
        const Scan result = scanner.read_double(value);
        if (result != Scan::ok)
            return scan_error(result, scanner, name, context, "a number");
        if (const std::string problem = value_problem("value " + std::to_string(extras + 3), value);
            !problem.empty()) {
            return element_error(ErrorCode::invalid_mesh, scanner, name, context, problem);
        }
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
    keep_vertex_extras(layout, read.data(), extras, values);
    return {};
}

Status read_vertex(TextScanner& scanner, const std::string& name, const OffLayout& layout,
                   std::uint64_t index, Mesh& mesh, OffValues& values) {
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
    return read_vertex_extras(scanner, name, layout, "vertex " + std::to_string(index), values);
}

// The 0 to 4 values after a face's indices.
Status read_face_colour(TextScanner& scanner, const std::string& name, const std::string& context,
                        OffValues& values) {
    int count = 0;
    for (; count < k_max_face_colour_values && !scanner.at_line_end(); ++count) {
        double value = 0.0;
        const Scan result = scanner.read_double(value);
        if (result == Scan::missing || result == Scan::malformed) {
            return trailing_error(scanner, name, context, "the vertex indices");
        }
        if (result == Scan::out_of_range)
            return scan_error(result, scanner, name, context, "a colour value");
        if (const std::string problem =
                value_problem("colour value " + std::to_string(count), value);
            !problem.empty()) {
            return element_error(ErrorCode::invalid_mesh, scanner, name, context, problem);
        }
        values.face_colours.push_back(value);
    }
    if (!scanner.at_line_end()) {
        return trailing_error(scanner, name, context, "the vertex indices and colour");
    }
    if (values.face_colour_components == -1)
        values.face_colour_components = count;
    if (values.face_colour_components != count)
        values.face_colour_components = -2;
    return {};
}

// `coloured` counts the faces whose line ends with a colour.
Status read_face(TextScanner& scanner, const std::string& name, std::uint64_t index, Mesh& mesh,
                 std::uint64_t& coloured, OffValues& values) {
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
    if (!scanner.at_line_end())
        ++coloured;
    return read_face_colour(scanner, name, context(), values);
}

MeshAttribute off_attribute(const char* name, AttributeMeaning meaning, AttributeScope scope,
                            std::uint32_t components, std::vector<double> values) {
    MeshAttribute attribute;
    attribute.name = name;
    attribute.meaning = meaning;
    attribute.scope = scope;
    attribute.components = components;
    attribute.type =
        meaning == AttributeMeaning::colour && all_bytes(values) ? ScalarType::u8 : ScalarType::f32;
    for (double& value : values)
        value = held_value(value, attribute.type);
    attribute.values = std::move(values);
    return attribute;
}

// The values read, as the mesh's attributes (a float that does not fit float is refused).
Status keep_values(const std::string& name, const OffLayout& layout, OffValues& values, Mesh& mesh,
                   NotKeptTally& not_kept) {
    if (layout.normals) {
        mesh.attributes.push_back(off_attribute("normal", AttributeMeaning::normal,
                                                AttributeScope::vertex, 3,
                                                std::move(values.normals)));
    }
    if (layout.colours && values.colour_components < 0) {
        not_kept.note("OFF vertex colours (3 values on some vertices, 4 on others)", "C",
                      layout.vertex_count, CountUnit::vertices);
    } else if (layout.colours) {
        mesh.attributes.push_back(off_attribute(
            "colour", AttributeMeaning::colour, AttributeScope::vertex,
            static_cast<std::uint32_t>(values.colour_components), std::move(values.colours)));
    }
    if (layout.texture_coordinates) {
        mesh.attributes.push_back(off_attribute("texcoord", AttributeMeaning::texcoord,
                                                AttributeScope::vertex, 2,
                                                std::move(values.texcoords)));
    }
    const int face_components = values.face_colour_components;
    if (face_components == 3 || face_components == 4) {
        mesh.attributes.push_back(off_attribute(
            "colour", AttributeMeaning::colour, AttributeScope::face,
            static_cast<std::uint32_t>(face_components), std::move(values.face_colours)));
    }
    for (const MeshAttribute& attribute : mesh.attributes) {
        for (const double value : attribute.values) {
            if (!std::isfinite(value)) {
                return file_error(ErrorCode::invalid_mesh, name,
                                  "a " + attribute.name + " value does not fit a float");
            }
        }
    }
    return {};
}

Status read_body(TextScanner& scanner, const std::string& name, const OffLayout& layout, Mesh& mesh,
                 NotKeptTally& not_kept) {
    OffValues values;
    for (std::uint64_t v = 0; v < layout.vertex_count; ++v) {
        if (!scanner.skip_empty_lines()) {
            return line_error(ErrorCode::parse_error, name, scanner.line(),
                              "file ends after " + std::to_string(v) + " of the " +
                                  std::to_string(layout.vertex_count) +
                                  " vertices the header declares");
        }
        PMC_TRY(read_vertex(scanner, name, layout, v, mesh, values));
        scanner.next_line();
    }
    std::uint64_t coloured = 0;
    for (std::uint64_t f = 0; f < layout.face_count; ++f) {
        if (!scanner.skip_empty_lines()) {
            return line_error(ErrorCode::parse_error, name, scanner.line(),
                              "file ends after " + std::to_string(f) + " of the " +
                                  std::to_string(layout.face_count) + " faces the header declares");
        }
        PMC_TRY(read_face(scanner, name, f, mesh, coloured, values));
        scanner.next_line();
    }
    if (values.face_colour_components != 3 && values.face_colour_components != 4) {
        not_kept.note("OFF face colours", "", coloured, CountUnit::faces);
    }
    if (scanner.skip_empty_lines()) {
        return line_error(ErrorCode::parse_error, name, scanner.line(),
                          "unexpected " + scanner.quote_token() + " after the " +
                              std::to_string(layout.face_count) +
                              " faces the header declares (more records than declared?)");
    }
    return keep_values(name, layout, values, mesh, not_kept);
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

namespace {

// What the OFF file holds: the first vertex normal (N), vertex colour (C) and face colour.
struct OffPlan {
    const MeshAttribute* normal = nullptr;
    const MeshAttribute* colour = nullptr;
    const MeshAttribute* face_colour = nullptr;
};

OffPlan off_plan(const Mesh& mesh) {
    OffPlan plan;
    for (const MeshAttribute& a : mesh.attributes) {
        const bool colour =
            a.meaning == AttributeMeaning::colour && (a.components == 3 || a.components == 4);
        if (a.scope == AttributeScope::vertex && a.meaning == AttributeMeaning::normal &&
            a.components == 3 && plan.normal == nullptr) {
            plan.normal = &a;
        } else if (a.scope == AttributeScope::vertex && colour && plan.colour == nullptr) {
            plan.colour = &a;
        } else if (a.scope == AttributeScope::face && colour && plan.face_colour == nullptr) {
            plan.face_colour = &a;
        }
    }
    return plan;
}

// " v0 v1 ..." of row r, in the attribute's type.
void append_row(std::string& out, const MeshAttribute* attribute, std::size_t r) {
    if (attribute == nullptr)
        return;
    for (const double value : attribute->row(r)) {
        out += ' ';
        append_value(out, value, attribute->type);
    }
}

// The type the OFF reader gives these colour values back as.
ScalarType off_colour_type(const MeshAttribute& colour) {
    return all_bytes(colour.values) ? ScalarType::u8 : ScalarType::f32;
}

}  // namespace

std::string format_off(const Mesh& mesh) {
    const OffPlan plan = off_plan(mesh);
    std::string out = plan.colour != nullptr ? "C" : "";
    out += plan.normal != nullptr ? "NOFF\n" : "OFF\n";
    append_uint(out, mesh.vertex_count());
    out += ' ';
    append_uint(out, mesh.face_count());
    out += " 0\n";
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const Vec3d& p = mesh.positions[v];
        append_double(out, p[0]);
        out += ' ';
        append_double(out, p[1]);
        out += ' ';
        append_double(out, p[2]);
        append_row(out, plan.normal, v);
        append_row(out, plan.colour, v);
        out += '\n';
    }
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        append_uint(out, mesh.face_degree(f));
        for (const std::uint32_t v : mesh.face(f)) {
            out += ' ';
            append_uint(out, v);
        }
        append_row(out, plan.face_colour, f);
        out += '\n';
    }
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
    const OffPlan plan = off_plan(mesh);
    for (const MeshAttribute& attribute : mesh.attributes) {
        const bool colour = &attribute == plan.colour || &attribute == plan.face_colour;
        if (!colour && &attribute != plan.normal) {
            dropped.push_back(std::string("OFF cannot hold ") + attribute.name + " (" +
                              meaning_name(attribute.meaning) + ", " + scope_name(attribute.scope) +
                              "; dropped)");
        } else if (colour ? off_colour_type(attribute) != attribute.type
                          : attribute.type != ScalarType::f32) {
            dropped.push_back(
                "OFF has no types (" + attribute.name + " reads back as " +
                scalar_type_name(colour ? off_colour_type(attribute) : ScalarType::f32) + ")");
        }
    }
    if (!mesh.metadata.empty()) {
        dropped.push_back("OFF cannot hold metadata lines (" + grouped_count(mesh.metadata.size()) +
                          (mesh.metadata.size() == 1 ? " line" : " lines") + " dropped)");
    }
    return dropped;
}

}  // namespace pmc::io::detail

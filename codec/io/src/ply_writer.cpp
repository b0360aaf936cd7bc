// PLY output, ASCII or binary of either endianness, always exact:
// - Binary positions are stored as float when every coordinate of the mesh converts to float
//   and back unchanged (meshes that came from float files), else as double.
// - ASCII positions are declared double and written in shortest round-trip form.
// - Index and list-count types are the smallest unsigned types that hold the mesh's vertex
//   indices and face degrees (no limit on degree or vertex count). Faces are written as they
//   are: any degree, repeated vertices.
// - Attributes: vertex scope as vertex properties, face scope as face properties, corner scope
//   as face lists (face and corner ones in the mesh's order), each of the attribute's type; labels
//   and corner attributes other than a `texcoord` list carry the pmc comments of
//   ply_attributes.hpp, metadata lines are comment and obj_info lines (other keywords as
//   pmc-metadata comments), so that the reader gives the mesh back. Property names: the attribute's
//   component names, else PLY's usual ones (red green blue alpha, nx ny nz, s t), else the
//   attribute's name (with _0, _1, ... for several components), blanks made '_' and a suffix added
//   where a name is taken.
// - Lines become an `edge` element (vertex1, vertex2), the one PLY convention for them that
//   common tools read: a polyline of n > 2 vertices is written as its n - 1 segments, which
//   not_written_ply() reports, and so are points, which PLY cannot hold. Without lines the
//   element is left out, so the files of line-free meshes stay as they were.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "attribute_rules.hpp"
#include "formats.hpp"
#include "number_format.hpp"
#include "ply_attributes.hpp"
#include "ply_header.hpp"

namespace pmc::io::detail {

namespace {

bool float_is_exact(double value) {
    if (!(std::abs(value) <= static_cast<double>(std::numeric_limits<float>::max()))) {
        return false;  // also NaN; converting an out-of-range double to float is undefined
    }
    return static_cast<double>(static_cast<float>(value)) == value;
}

bool positions_fit_float(const Mesh& mesh) {
    for (const Vec3d& p : mesh.positions) {
        if (!float_is_exact(p[0]) || !float_is_exact(p[1]) || !float_is_exact(p[2])) {
            return false;
        }
    }
    return true;
}

PlyType smallest_unsigned_for(std::uint64_t max_value) {
    if (max_value <= 0xff)
        return PlyType::uint8;
    if (max_value <= 0xffff)
        return PlyType::uint16;
    return PlyType::uint32;
}

std::size_t segment_count(const Mesh& mesh) {
    std::size_t segments = 0;
    for (std::size_t l = 0; l < mesh.line_count(); ++l) {
        const std::size_t length = mesh.line(l).size();
        segments += length == 0 ? 0 : length - 1;
    }
    return segments;
}

// Calls f(a) for each attribute of `scope`, in order.
template <class F>
void for_each_attribute(const Mesh& mesh, AttributeScope scope, F&& f) {
    for (std::size_t a = 0; a < mesh.attributes.size(); ++a) {
        if (mesh.attributes[a].scope == scope)
            f(a);
    }
}

// Calls f(a) for each face and corner attribute (the face element's properties), in order.
template <class F>
void for_each_face_attribute(const Mesh& mesh, F&& f) {
    for (std::size_t a = 0; a < mesh.attributes.size(); ++a) {
        if (mesh.attributes[a].scope != AttributeScope::vertex)
            f(a);
    }
}

// How many corners of face f have a row of a corner attribute.
std::size_t corner_rows_in_face(const Mesh& mesh, const MeshAttribute& attribute, std::size_t f) {
    std::size_t rows = 0;
    for (std::size_t k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k)
        rows += attribute.corners[k] != MeshAttribute::k_no_row ? 1 : 0;
    return rows;
}

bool is_plain_texcoord_list(const MeshAttribute& attribute, std::string_view property) {
    return attribute.meaning == AttributeMeaning::texcoord && attribute.components == 2 &&
           property == "texcoord";
}

// A PLY word: blanks and control characters become '_'.
std::string ply_word(std::string_view name) {
    std::string word(name.empty() ? std::string_view("attribute") : name);
    for (char& c : word) {
        if (static_cast<unsigned char>(c) <= ' ' || c == 0x7f)
            c = '_';
    }
    return word;
}

// The names an attribute's properties would have, before they are made unique.
std::vector<std::string> wanted_names(const MeshAttribute& attribute) {
    static constexpr const char* k_colour[] = {"red", "green", "blue", "alpha"};
    static constexpr const char* k_normal[] = {"nx", "ny", "nz"};
    static constexpr const char* k_texcoord[] = {"s", "t"};
    const std::uint32_t n = attribute.components;
    std::vector<std::string> names;
    if (attribute.scope == AttributeScope::corner) {
        names.push_back(attribute.meaning == AttributeMeaning::texcoord && n == 2
                            ? std::string("texcoord")
                            : ply_word(attribute.name));
        return names;
    }
    const bool named =
        attribute.component_names.size() == n &&
        std::none_of(attribute.component_names.begin(), attribute.component_names.end(),
                     [](const std::string& name) { return name.empty(); });
    for (std::uint32_t c = 0; c < n; ++c) {
        if (named) {
            names.push_back(ply_word(attribute.component_names[c]));
        } else if (attribute.meaning == AttributeMeaning::colour && (n == 3 || n == 4)) {
            names.emplace_back(k_colour[c]);
        } else if (attribute.meaning == AttributeMeaning::normal && n == 3) {
            names.emplace_back(k_normal[c]);
        } else if (attribute.meaning == AttributeMeaning::texcoord && n == 2) {
            names.emplace_back(k_texcoord[c]);
        } else if (n == 1) {
            names.push_back(ply_word(attribute.name));
        } else {
            names.push_back(ply_word(attribute.name) + "_" + std::to_string(c));
        }
    }
    return names;
}

struct PlyAttributeNames {
    std::vector<std::vector<std::string>> properties;  // per attribute (corner: the list's)
    std::vector<PlyType> corner_counts;                // per attribute: its list count type
    std::vector<std::string> renamed;                  // names that were taken, as wanted
};

PlyAttributeNames ply_attribute_names(const Mesh& mesh) {
    PlyAttributeNames names;
    std::vector<std::string> vertex_taken{"x", "y", "z"};
    std::vector<std::string> face_taken{"vertex_indices", "vertex_index"};
    std::size_t max_degree = 0;
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
        max_degree = std::max(max_degree, mesh.face_degree(f));
    for (std::size_t a = 0; a < mesh.attributes.size(); ++a) {
        const MeshAttribute& attribute = mesh.attributes[a];
        std::vector<std::string>& taken =
            attribute.scope == AttributeScope::vertex ? vertex_taken : face_taken;
        std::vector<std::string> wanted = wanted_names(attribute);
        for (std::string& name : wanted) {
            const auto is_taken = [&] {
                return std::find(taken.begin(), taken.end(), name) != taken.end();
            };
            if (is_taken()) {
                names.renamed.push_back(name);
                const std::string original = name;
                for (int suffix = 2; is_taken(); ++suffix)
                    name = original + "_" + std::to_string(suffix);
            }
            taken.push_back(name);
        }
        names.properties.push_back(std::move(wanted));
        names.corner_counts.push_back(smallest_unsigned_for(max_degree * attribute.components));
    }
    return names;
}

struct PlyLayout {
    PlyType position = PlyType::float64;
    PlyType count = PlyType::uint8;
    PlyType index = PlyType::uint32;
};

PlyLayout choose_layout(const Mesh& mesh, PlyEncoding encoding) {
    PlyLayout layout;
    if (encoding != PlyEncoding::ascii && positions_fit_float(mesh)) {
        layout.position = PlyType::float32;
    }
    std::size_t max_degree = 0;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        max_degree = std::max(max_degree, mesh.face_degree(f));
    }
    layout.count = smallest_unsigned_for(max_degree);
    layout.index = smallest_unsigned_for(mesh.vertex_count() == 0 ? 0 : mesh.vertex_count() - 1);
    return layout;
}

const char* encoding_name(PlyEncoding encoding) {
    switch (encoding) {
        case PlyEncoding::ascii:
            return "ascii";
        case PlyEncoding::binary_little_endian:
            return "binary_little_endian";
        case PlyEncoding::binary_big_endian:
            return "binary_big_endian";
    }
    return "ascii";
}

void append_property(std::string& out, PlyType type, std::string_view name) {
    out.append("property ").append(ply_type_name(type)).append(" ").append(name).append("\n");
}

void append_comment(std::string& out, std::string_view keyword, std::string_view text) {
    out.append(keyword).append(" ").append(text).append("\n");
}

// The metadata lines, then the pmc comments (ply_attributes.hpp) of labels and corner lists.
void append_comments(std::string& out, const Mesh& mesh, const PlyAttributeNames& names) {
    for (const MetadataLine& line : mesh.metadata) {
        if (line.keyword == "comment" || line.keyword == "obj_info") {
            append_comment(out, line.keyword, line.text);
        } else {
            append_comment(out, "comment",
                           std::string(k_metadata_comment) + " " + line.keyword + " " + line.text);
        }
    }
    for (std::size_t a = 0; a < mesh.attributes.size(); ++a) {
        const MeshAttribute& attribute = mesh.attributes[a];
        const std::string& property = names.properties[a].front();
        if (attribute.meaning == AttributeMeaning::label &&
            attribute.scope == AttributeScope::face) {
            for (const std::string& label : attribute.labels) {
                append_comment(out, "comment",
                               std::string(k_label_comment) + " " + property + " " + label);
            }
        }
        if (attribute.scope == AttributeScope::corner &&
            !is_plain_texcoord_list(attribute, property)) {
            append_comment(out, "comment",
                           std::string(k_corner_comment) + " " + property + " " +
                               meaning_name(attribute.meaning) + " " +
                               std::to_string(attribute.components));
        }
    }
}

void append_header(std::string& out, const Mesh& mesh, PlyEncoding encoding,
                   const PlyLayout& layout, const PlyAttributeNames& names) {
    out += "ply\nformat ";
    out += encoding_name(encoding);
    out += " 1.0\n";
    append_comments(out, mesh, names);
    out += "element vertex ";
    append_uint(out, mesh.vertex_count());
    out += '\n';
    for (const char* axis : {"x", "y", "z"})
        append_property(out, layout.position, axis);
    for_each_attribute(mesh, AttributeScope::vertex, [&](std::size_t a) {
        for (const std::string& name : names.properties[a])
            append_property(out, ply_type_of(mesh.attributes[a].type), name);
    });
    out += "element face ";
    append_uint(out, mesh.face_count());
    out += "\nproperty list ";
    out += ply_type_name(layout.count);
    out += ' ';
    out += ply_type_name(layout.index);
    out += " vertex_indices\n";
    for_each_face_attribute(mesh, [&](std::size_t a) {
        if (mesh.attributes[a].scope == AttributeScope::face) {
            for (const std::string& name : names.properties[a])
                append_property(out, ply_type_of(mesh.attributes[a].type), name);
            return;
        }
        out.append("property list ")
            .append(ply_type_name(names.corner_counts[a]))
            .append(" ")
            .append(ply_type_name(ply_type_of(mesh.attributes[a].type)))
            .append(" ")
            .append(names.properties[a].front())
            .append("\n");
    });
    if (const std::size_t segments = segment_count(mesh); segments != 0) {
        out += "element edge ";
        append_uint(out, segments);
        out += '\n';
        for (const char* end : {"vertex1", "vertex2"})
            append_property(out, layout.index, end);
    }
    out += "end_header\n";
}

// Calls emit(a, b) for every segment of every line, in order.
template <class Emit>
void for_each_segment(const Mesh& mesh, Emit&& emit) {
    for (std::size_t l = 0; l < mesh.line_count(); ++l) {
        const std::span<const std::uint32_t> line = mesh.line(l);
        for (std::size_t k = 1; k < line.size(); ++k)
            emit(line[k - 1], line[k]);
    }
}

// Values as ASCII text: blank-separated, one record per line.
class AsciiSink {
  public:
    explicit AsciiSink(std::string& out) : m_out(out) {}

    void position(PlyType, double value) {
        separate();
        append_double(m_out, value);
    }
    void unsigned_value(PlyType, std::uint64_t value) {
        separate();
        append_uint(m_out, value);
    }
    void value(ScalarType type, double value) {
        separate();
        append_value(m_out, value, type);
    }
    void end_record() {
        m_out += '\n';
        m_first = true;
    }

  private:
    void separate() {
        if (!m_first)
            m_out += ' ';
        m_first = false;
    }
    std::string& m_out;
    bool m_first = true;
};

// Values as binary bytes of either endianness.
class BinarySink {
  public:
    BinarySink(std::string& out, bool big_endian)
        : m_out(out), m_swap(big_endian != (std::endian::native == std::endian::big)) {}

    void position(PlyType type, double value) {
        if (type == PlyType::float32) {
            put(static_cast<float>(value));
        } else {
            put(value);
        }
    }
    // Integer values of a type chosen by choose_layout, so they always fit.
    void unsigned_value(PlyType type, std::uint64_t value) {
        switch (type) {
            case PlyType::uint8:
                put(static_cast<std::uint8_t>(value));
                break;
            case PlyType::uint16:
                put(static_cast<std::uint16_t>(value));
                break;
            default:
                put(static_cast<std::uint32_t>(value));
                break;
        }
    }
    // Values representable in `type` (mesh.hpp's contract for attribute values).
    void value(ScalarType type, double value) {
        switch (type) {
            case ScalarType::i8:
                return put(static_cast<std::int8_t>(value));
            case ScalarType::u8:
                return put(static_cast<std::uint8_t>(value));
            case ScalarType::i16:
                return put(static_cast<std::int16_t>(value));
            case ScalarType::u16:
                return put(static_cast<std::uint16_t>(value));
            case ScalarType::i32:
                return put(static_cast<std::int32_t>(value));
            case ScalarType::u32:
                return put(static_cast<std::uint32_t>(value));
            case ScalarType::f32:
                return put(static_cast<float>(value));
            case ScalarType::f64:
                return put(value);
        }
    }
    void end_record() {}

  private:
    template <typename T>
    void put(T value) {
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, &value, sizeof(T));
        if (m_swap) {
            for (std::size_t i = 0; i < sizeof(T) / 2; ++i) {
                std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
            }
        }
        m_out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
    }

    std::string& m_out;
    bool m_swap;
};

// A corner attribute's list for face f: every corner's row, or nothing when no corner has one
// (a corner without a row among corners with one is written as zeros: not_written_ply).
template <class Sink>
void put_corner_list(Sink& sink, const Mesh& mesh, const MeshAttribute& attribute, PlyType count,
                     std::size_t f) {
    const std::size_t begin = mesh.face_offsets[f];
    const std::size_t degree = mesh.face_degree(f);
    const bool any = corner_rows_in_face(mesh, attribute, f) != 0;
    sink.unsigned_value(count, any ? degree * attribute.components : 0);
    for (std::size_t k = 0; any && k < degree; ++k) {
        const std::uint32_t row = attribute.corners[begin + k];
        for (std::uint32_t c = 0; c < attribute.components; ++c) {
            sink.value(attribute.type, row == MeshAttribute::k_no_row
                                           ? 0.0
                                           : attribute.values[row * attribute.components + c]);
        }
    }
}

template <class Sink>
void put_body(Sink& sink, const Mesh& mesh, const PlyLayout& layout,
              const PlyAttributeNames& names) {
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        for (const double value : mesh.positions[v])
            sink.position(layout.position, value);
        for_each_attribute(mesh, AttributeScope::vertex, [&](std::size_t a) {
            const MeshAttribute& attribute = mesh.attributes[a];
            for (const double value : attribute.row(v))
                sink.value(attribute.type, value);
        });
        sink.end_record();
    }
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        sink.unsigned_value(layout.count, mesh.face_degree(f));
        for (const std::uint32_t v : mesh.face(f))
            sink.unsigned_value(layout.index, v);
        for_each_face_attribute(mesh, [&](std::size_t a) {
            const MeshAttribute& attribute = mesh.attributes[a];
            if (attribute.scope == AttributeScope::corner) {
                put_corner_list(sink, mesh, attribute, names.corner_counts[a], f);
                return;
            }
            for (const double value : attribute.row(f))
                sink.value(attribute.type, value);
        });
        sink.end_record();
    }
    for_each_segment(mesh, [&](std::uint32_t a, std::uint32_t b) {
        sink.unsigned_value(layout.index, a);
        sink.unsigned_value(layout.index, b);
        sink.end_record();
    });
}

// What PLY changes of the attributes: labels it cannot name, corners without a row among
// corners with one.
void note_attribute_changes(const Mesh& mesh, NotKept& changed) {
    for (const MeshAttribute& attribute : mesh.attributes) {
        if (attribute.meaning == AttributeMeaning::label &&
            (attribute.scope != AttributeScope::face || attribute.labels.empty())) {
            changed.push_back("PLY names labels only of face attributes that have some (" +
                              attribute.name + " reads back as a scalar)");
        }
        if (attribute.scope != AttributeScope::corner)
            continue;
        std::size_t zeros = 0;
        for (std::size_t f = 0; f < mesh.face_count(); ++f) {
            const std::size_t rows = corner_rows_in_face(mesh, attribute, f);
            zeros += rows == 0 ? 0 : mesh.face_degree(f) - rows;
        }
        if (zeros != 0) {
            changed.push_back(
                "PLY cannot hold a corner without a row in a face whose other "
                "corners have one (" +
                grouped_count(zeros) + " corners of " + attribute.name + " written as zeros)");
        }
    }
}

}  // namespace

std::string format_ply(const Mesh& mesh, PlyEncoding encoding) {
    const PlyLayout layout = choose_layout(mesh, encoding);
    const PlyAttributeNames names = ply_attribute_names(mesh);
    std::string out;
    append_header(out, mesh, encoding, layout, names);
    if (encoding == PlyEncoding::ascii) {
        AsciiSink sink(out);
        put_body(sink, mesh, layout, names);
    } else {
        out.reserve(out.size() + mesh.vertex_count() * 3 * ply_type_size(layout.position) +
                    mesh.face_count() * ply_type_size(layout.count) +
                    (mesh.face_indices.size() + 2 * segment_count(mesh)) *
                        ply_type_size(layout.index));
        BinarySink sink(out, encoding == PlyEncoding::binary_big_endian);
        put_body(sink, mesh, layout, names);
    }
    return out;
}

NotKept not_written_ply(const Mesh& mesh) {
    NotKept changed;
    std::size_t long_lines = 0;
    for (std::size_t l = 0; l < mesh.line_count(); ++l)
        long_lines += mesh.line(l).size() > 2 ? 1 : 0;
    if (long_lines != 0) {
        changed.push_back("PLY edges hold only segments (" + grouped_count(long_lines) +
                          (long_lines == 1 ? " polyline" : " polylines") +
                          " of more than 2 vertices written as " +
                          grouped_count(segment_count(mesh)) + " segments)");
    }
    if (!mesh.point_indices.empty()) {
        changed.push_back("PLY cannot hold points (" + grouped_count(mesh.point_indices.size()) +
                          (mesh.point_indices.size() == 1 ? " point" : " points") + " dropped)");
    }
    note_attribute_changes(mesh, changed);
    const PlyAttributeNames names = ply_attribute_names(mesh);
    for (const std::string& name : names.renamed) {
        changed.push_back("PLY property names must be unique (a second " + name +
                          " renamed; it reads back under its new name)");
    }
    return changed;
}

}  // namespace pmc::io::detail

// OBJ output: positions in shortest round-trip form, then what OBJ can hold of the attributes
// (obj_attributes.hpp reads them back):
// - the first vertex colour (3 or 4 components) on the v lines as "v x y z r g b": floats as
//   they are, u8 and u16 colours scaled to 0..1, alpha dropped (not_written_obj says so);
// - the first texture coordinate (2 or 3 components) and the first normal (3) as vt and vn
//   tables with "f v/vt/vn" corners: a corner attribute's table and rows as they are, a vertex
//   attribute as one row per vertex;
// - face labels named usemtl, g, o or s as those statements, before each face whose label
//   differs from the previous face's (a face back to -1 after a label cannot be said);
// - mtllib metadata lines at the top.
// Everything else is named by not_written_obj().

#include <algorithm>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "attribute_rules.hpp"
#include "formats.hpp"
#include "number_format.hpp"
#include "obj_attributes.hpp"

namespace pmc::io::detail {

namespace {

// Which attributes the OBJ file holds.
struct ObjPlan {
    const MeshAttribute* colour = nullptr;
    const MeshAttribute* texcoord = nullptr;
    const MeshAttribute* normal = nullptr;
    std::array<const MeshAttribute*, k_obj_label_keywords.size()> labels{};

    bool holds(const MeshAttribute& attribute) const {
        return &attribute == colour || &attribute == texcoord || &attribute == normal ||
               std::find(labels.begin(), labels.end(), &attribute) != labels.end();
    }
};

bool per_vertex_or_corner(const MeshAttribute& attribute) {
    return attribute.scope == AttributeScope::vertex || attribute.scope == AttributeScope::corner;
}

ObjPlan obj_plan(const Mesh& mesh) {
    ObjPlan plan;
    for (const MeshAttribute& a : mesh.attributes) {
        const std::uint32_t n = a.components;
        if (a.meaning == AttributeMeaning::colour && a.scope == AttributeScope::vertex &&
            (n == 3 || n == 4) && plan.colour == nullptr) {
            plan.colour = &a;
        } else if (a.meaning == AttributeMeaning::texcoord && per_vertex_or_corner(a) &&
                   (n == 2 || n == 3) && plan.texcoord == nullptr) {
            plan.texcoord = &a;
        } else if (a.meaning == AttributeMeaning::normal && per_vertex_or_corner(a) && n == 3 &&
                   plan.normal == nullptr) {
            plan.normal = &a;
        } else if (a.meaning == AttributeMeaning::label && a.scope == AttributeScope::face) {
            if (const std::optional<ObjLabel> label = obj_label_of(a.name)) {
                const auto& slot = plan.labels[static_cast<std::size_t>(*label)];
                if (slot == nullptr)
                    plan.labels[static_cast<std::size_t>(*label)] = &a;
            }
        }
    }
    return plan;
}

// The scale OBJ's float colours get: unsigned integer colours to 0..1.
double colour_scale(ScalarType type) {
    switch (type) {
        case ScalarType::u8:
            return 255.0;
        case ScalarType::u16:
            return 65535.0;
        default:
            return 1.0;
    }
}

// OBJ's tables are read back as f32 (obj_attributes.hpp), so f32 values are written as floats.
ScalarType obj_value_type(const MeshAttribute& attribute) {
    return attribute.type == ScalarType::f64 ? ScalarType::f64 : ScalarType::f32;
}

void append_table(std::string& out, const char* keyword, const Mesh& mesh,
                  const MeshAttribute& attribute) {
    const std::size_t rows =
        attribute.scope == AttributeScope::vertex ? mesh.vertex_count() : attribute.rows();
    for (std::size_t r = 0; r < rows; ++r) {
        out += keyword;
        for (const double value : attribute.row(r)) {
            out += ' ';
            append_value(out, value, obj_value_type(attribute));
        }
        out += '\n';
    }
}

void append_vertices(std::string& out, const Mesh& mesh, const MeshAttribute* colour) {
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const Vec3d& p = mesh.positions[v];
        out += "v ";
        if (colour == nullptr) {
            append_point_line(out, p);
            continue;
        }
        for (const double value : p) {
            append_double(out, value);
            out += ' ';
        }
        const double scale = colour_scale(colour->type);
        for (std::size_t c = 0; c < 3; ++c) {
            append_value(out, colour->row(v)[c] / scale, ScalarType::f32);
            out += c == 2 ? '\n' : ' ';
        }
    }
}

// The 1-based row of corner `corner` (whose vertex is `vertex`), or 0 for none.
std::uint64_t corner_row(const MeshAttribute* attribute, std::size_t corner, std::uint32_t vertex) {
    if (attribute == nullptr)
        return 0;
    if (attribute->scope == AttributeScope::vertex)
        return std::uint64_t{vertex} + 1;
    const std::uint32_t row = attribute->corners[corner];
    return row == MeshAttribute::k_no_row ? 0 : std::uint64_t{row} + 1;
}

void append_face(std::string& out, const Mesh& mesh, const ObjPlan& plan, std::size_t f) {
    out += 'f';
    const std::size_t begin = mesh.face_offsets[f];
    const std::span<const std::uint32_t> face = mesh.face(f);
    for (std::size_t k = 0; k < face.size(); ++k) {
        out += ' ';
        append_uint(out, std::uint64_t{face[k]} + 1);
        const std::uint64_t vt = corner_row(plan.texcoord, begin + k, face[k]);
        const std::uint64_t vn = corner_row(plan.normal, begin + k, face[k]);
        if (vt == 0 && vn == 0)
            continue;
        out += '/';
        if (vt != 0)
            append_uint(out, vt);
        if (vn != 0) {
            out += '/';
            append_uint(out, vn);
        }
    }
    out += '\n';
}

// The label statements face f starts: those whose value differs from the previous face's.
void append_label_statements(std::string& out, const ObjPlan& plan, std::size_t f) {
    for (std::size_t i = 0; i < plan.labels.size(); ++i) {
        const MeshAttribute* label = plan.labels[i];
        if (label == nullptr)
            continue;
        const double value = label->values[f];
        const double previous = f == 0 ? -1.0 : label->values[f - 1];
        if (value == previous || value < 0.0)
            continue;
        out.append(k_obj_label_keywords[i])
            .append(" ")
            .append(label->labels[static_cast<std::size_t>(value)])
            .append("\n");
    }
}

// One statement of 1-based vertex numbers: "l 4 5", "p 3".
void append_element(std::string& out, char keyword, std::span<const std::uint32_t> vertices) {
    out += keyword;
    for (const std::uint32_t v : vertices) {
        out += ' ';
        append_uint(out, std::uint64_t{v} + 1);
    }
    out += '\n';
}

std::size_t faces_back_to_no_label(const MeshAttribute& label) {
    std::size_t count = 0;
    for (std::size_t f = 1; f < label.values.size(); ++f)
        count += label.values[f] < 0.0 && label.values[f - 1] >= 0.0 ? 1 : 0;
    return count;
}

// What OBJ changes of an attribute it holds.
void note_changes(const MeshAttribute& attribute, const ObjPlan& plan, NotKept& changed) {
    if (&attribute == plan.colour && colour_scale(attribute.type) != 1.0) {
        changed.push_back("OBJ colours are floats (" + attribute.name + ": " +
                          scalar_type_name(attribute.type) + " written scaled to 0..1)");
    }
    if (&attribute == plan.colour && attribute.components == 4) {
        changed.push_back("OBJ colours have no alpha (" + attribute.name + ": alpha dropped)");
    }
    if (attribute.meaning != AttributeMeaning::label && attribute.type != ScalarType::f32 &&
        colour_scale(attribute.type) == 1.0) {
        changed.push_back("OBJ values read back as float (" + attribute.name + ": " +
                          scalar_type_name(attribute.type) + ")");
    }
    if (attribute.scope == AttributeScope::vertex && &attribute != plan.colour) {
        changed.push_back("OBJ holds " + attribute.name + " per corner (one row per vertex)");
    }
    if (attribute.meaning == AttributeMeaning::label) {
        std::vector<bool> used(attribute.labels.size(), false);
        for (const double value : attribute.values) {
            if (value >= 0.0)
                used[static_cast<std::size_t>(value)] = true;
        }
        if (const auto unused = std::count(used.begin(), used.end(), false); unused != 0) {
            changed.push_back("OBJ holds only the labels some face has (" + attribute.name + ": " +
                              grouped_count(static_cast<std::uint64_t>(unused)) +
                              " unused dropped)");
        }
        if (const std::size_t back = faces_back_to_no_label(attribute); back != 0) {
            changed.push_back("OBJ cannot return to no " + attribute.name + " (" +
                              grouped_count(back) + " faces keep the previous label)");
        }
    }
}

}  // namespace

std::string format_obj(const Mesh& mesh) {
    const ObjPlan plan = obj_plan(mesh);
    std::string out = "# pmc\n";
    for (const MetadataLine& line : mesh.metadata) {
        if (line.keyword == "mtllib")
            out.append("mtllib ").append(line.text).append("\n");
    }
    append_vertices(out, mesh, plan.colour);
    if (plan.texcoord != nullptr)
        append_table(out, "vt", mesh, *plan.texcoord);
    if (plan.normal != nullptr)
        append_table(out, "vn", mesh, *plan.normal);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        append_label_statements(out, plan, f);
        append_face(out, mesh, plan, f);
    }
    for (std::size_t l = 0; l < mesh.line_count(); ++l)
        append_element(out, 'l', mesh.line(l));
    for (const std::uint32_t v : mesh.point_indices) {
        out += "p ";
        append_uint(out, std::uint64_t{v} + 1);
        out += '\n';
    }
    return out;
}

NotKept not_written_obj(const Mesh& mesh) {
    const ObjPlan plan = obj_plan(mesh);
    NotKept changed;
    for (const MeshAttribute& attribute : mesh.attributes) {
        if (plan.holds(attribute)) {
            note_changes(attribute, plan, changed);
            continue;
        }
        changed.push_back(std::string("OBJ cannot hold ") + attribute.name + " (" +
                          meaning_name(attribute.meaning) + ", " + scope_name(attribute.scope) +
                          "; dropped)");
    }
    std::size_t other_metadata = 0;
    for (const MetadataLine& line : mesh.metadata)
        other_metadata += line.keyword == "mtllib" ? 0 : 1;
    if (other_metadata != 0) {
        changed.push_back("OBJ keeps only mtllib metadata lines (" + grouped_count(other_metadata) +
                          (other_metadata == 1 ? " line" : " lines") + " dropped)");
    }
    return changed;
}

}  // namespace pmc::io::detail

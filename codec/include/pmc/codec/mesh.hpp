#pragma once
// The plain polygon mesh shared by the codec, the mesh files, the CLI and the daemon.
// Faces are stored compressed-row: face f uses face_indices[face_offsets[f] ..
// face_offsets[f+1]), its vertices in order (counter-clockwise seen from outside). A face may
// have any degree and repeat a vertex (files hold such faces; the codec keeps them apart from
// the surface it decimates). Lines and points are the files' other elements (OBJ `l` and `p`):
// kept so a file round-trips, never part of the surface.
// Attributes (MeshAttribute below) are the files' other data: colours, normals, texture
// coordinates, scalar properties, materials, groups; metadata lines are what files say about
// themselves (OBJ mtllib, PLY comment and obj_info), kept as they are.
// Nothing here checks validity; see validate.hpp (check_mesh_elements) for what the codec takes.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace pmc {

using Vec3d = std::array<double, 3>;

// Where an attribute's rows belong: one row per vertex, per face, or per corner (a face's use of
// a vertex, in face_indices order) through an index table, as OBJ's `f v/vt/vn` does.
enum class AttributeScope : std::uint8_t { vertex = 0, face = 1, corner = 2 };

// What an attribute means, which picks how the codec codes it and how writers name it.
//   colour:   components 3 or 4 (red green blue [alpha]); integer types as they are, float types
//             in the file's own range (usually 0..1).
//   normal:   3 components; coded as a direction (octahedral) when every row is a unit vector
//             (within 1e-3), else as plain floats.
//   texcoord: 2 or 3 components (OBJ vt u v [w], PLY s t / u v / texture_u texture_v).
//   label:    1 component, an index into MeshAttribute::labels or -1 for none: OBJ usemtl,
//             g, o and s (the statement's text after the keyword is the label).
//   scalar:   any other property, 1 or more components, kept under its file's names.
enum class AttributeMeaning : std::uint8_t {
    colour = 0,
    normal = 1,
    texcoord = 2,
    label = 3,
    scalar = 4,
};

// The type a file stores each component as: integers are kept exactly, floats to the codec's
// precision options (codec.hpp) or bit for bit with exact attributes.
enum class ScalarType : std::uint8_t { i8 = 0, u8, i16, u16, i32, u32, f32, f64 };

struct MeshAttribute {
    // The file's name for it: "usemtl", "g", "o", "s", "vt", "vn", "v colour" for OBJ; the
    // property name for a single PLY property ("confidence"), or the group's name ("colour",
    // "normal", "texcoord") with component_names for a group of PLY properties.
    std::string name;
    AttributeMeaning meaning = AttributeMeaning::scalar;
    AttributeScope scope = AttributeScope::vertex;
    ScalarType type = ScalarType::f32;
    std::uint32_t components = 1;
    // The file's name of each component (PLY "red" "green" "blue"; "nx" "ny" "nz"; "s" "t"), or
    // empty when the format names none (OBJ). Writers that use names use these.
    std::vector<std::string> component_names;
    // rows() * components values, row-major; every value representable in `type` (an integer
    // type holds integers in its range). Vertex scope: one row per vertex; face scope: one per
    // face; corner scope: a table of rows that `corners` index.
    std::vector<double> values;
    // Corner scope only: one entry per corner (face_indices.size()), the row of that corner, or
    // k_no_row for a corner that has none (an OBJ face without vt among faces with it).
    std::vector<std::uint32_t> corners;
    // Label meaning only: the texts that a value (0-based) names; -1 is "no label".
    std::vector<std::string> labels;

    static constexpr std::uint32_t k_no_row = 0xffffffffu;
    std::size_t rows() const { return components == 0 ? 0 : values.size() / components; }
    std::span<const double> row(std::size_t r) const {
        return {values.data() + r * components, components};
    }
};

// A line a file says about itself, kept as it is: OBJ "mtllib", PLY "comment" and "obj_info".
// `text` is everything after the keyword and its following blank, without the line's end.
struct MetadataLine {
    std::string keyword;
    std::string text;
    bool operator==(const MetadataLine&) const = default;
};

struct Mesh {
    std::vector<Vec3d> positions;
    std::vector<std::uint32_t> face_offsets{0};  // size face_count() + 1, first element 0
    std::vector<std::uint32_t> face_indices;
    // Polylines of two or more vertices, compressed-row like the faces.
    std::vector<std::uint32_t> line_offsets{0};
    std::vector<std::uint32_t> line_indices;
    std::vector<std::uint32_t> point_indices;  // one vertex each
    std::vector<MeshAttribute> attributes;
    std::vector<MetadataLine> metadata;

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t face_count() const { return face_offsets.empty() ? 0 : face_offsets.size() - 1; }
    std::size_t face_degree(std::size_t f) const { return face_offsets[f + 1] - face_offsets[f]; }
    std::span<const std::uint32_t> face(std::size_t f) const {
        return {face_indices.data() + face_offsets[f], face_degree(f)};
    }
    std::size_t line_count() const { return line_offsets.empty() ? 0 : line_offsets.size() - 1; }
    std::span<const std::uint32_t> line(std::size_t l) const {
        return {line_indices.data() + line_offsets[l], line_offsets[l + 1] - line_offsets[l]};
    }

    void add_face(std::span<const std::uint32_t> vertices) {
        face_indices.insert(face_indices.end(), vertices.begin(), vertices.end());
        face_offsets.push_back(static_cast<std::uint32_t>(face_indices.size()));
    }
    void add_face(std::initializer_list<std::uint32_t> vertices) {
        add_face(std::span<const std::uint32_t>(vertices.begin(), vertices.size()));
    }
    void add_line(std::span<const std::uint32_t> vertices) {
        line_indices.insert(line_indices.end(), vertices.begin(), vertices.end());
        line_offsets.push_back(static_cast<std::uint32_t>(line_indices.size()));
    }
    void clear() {
        positions.clear();
        face_offsets.assign(1, 0);
        face_indices.clear();
        line_offsets.assign(1, 0);
        line_indices.clear();
        point_indices.clear();
        attributes.clear();
        metadata.clear();
    }
};

}  // namespace pmc

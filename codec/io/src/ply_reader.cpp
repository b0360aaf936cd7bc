// PLY bodies: the vertex, face, edge and tristrips elements, in whatever order the header gives
// them; every other element is skipped record by record (or in one step when its records have a
// fixed size). The element logic is a template over the value source (ply_sources.hpp), so
// ASCII and both binary encodings obey exactly the same rules. Whatever is skipped is reported
// as not kept (note_not_kept), by name and type.
//
// Vertices: scalar properties x, y, z of any numeric type, in any position; the other scalar
// properties are attributes (ply_attributes.hpp decides which), vertex lists are skipped.
// Faces: a list called vertex_indices (or vertex_index) with any integer count and index types,
// of any length (0, 1, 2 included) and possibly repeating a vertex: kept as the file says; the
// scalar face properties are face attributes and a `texcoord` list (or one a pmc-corner comment
// names) a corner attribute, holding components x degree values or none.
// Edges: an element `edge` with integer scalars vertex1 and vertex2 gives one two-vertex line
// per record (an `edge` element without them is skipped like any other).
//
// Triangle strips (the one deliberate conversion): a `tristrips` element holds lists in which
// -1 (for unsigned index types, the type's largest value) ends a strip. Strip s0 s1 s2 s3 ...
// gives triangles (s0 s1 s2), (s2 s1 s3), (s2 s3 s4), ...: the first vertex pair swaps on odd
// positions so that all triangles keep one orientation. Triangles that repeat a vertex are
// how strips encode swaps and restarts, not geometry, and are skipped; position parity still
// counts them.

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <string>
#include <type_traits>

#include "attribute_rules.hpp"
#include "coordinate_rules.hpp"
#include "formats.hpp"
#include "ply_attributes.hpp"
#include "ply_header.hpp"
#include "ply_sources.hpp"
#include "pmc/io/printable.hpp"

namespace pmc::io::detail {

namespace {

constexpr int k_no_property = -1;

// What the reader needs to know about the header, found and checked before the body.
struct PlyRoles {
    const PlyElement* vertex = nullptr;
    std::array<int, 3> xyz{k_no_property, k_no_property, k_no_property};
    int face_list = k_no_property;     // in the element named "face"
    int strip_list = k_no_property;    // in the element named "tristrips"
    const PlyElement* edge = nullptr;  // the element "edge", when it has vertex1 and vertex2
    std::array<int, 2> edge_ends{k_no_property, k_no_property};
    PlyAttributePlan plan;
};

Error header_error(const std::string& name, const PlyElement& element, std::string_view problem) {
    return line_error(ErrorCode::parse_error, name, element.header_line,
                      "element '" + element.name + "': " + std::string(problem));
}

Result<int> find_index_list(const PlyElement& element, const std::string& name,
                            std::initializer_list<std::string_view> candidates) {
    for (const std::string_view candidate : candidates) {
        const int index = element.find(candidate);
        if (index == k_no_property)
            continue;
        const PlyProperty& property = element.properties[static_cast<std::size_t>(index)];
        if (!property.is_list) {
            return header_error(name, element, "'" + property.name + "' must be a list");
        }
        if (!ply_type_is_integer(property.type)) {
            return header_error(name, element, "'" + property.name + "' must hold integer indices");
        }
        return index;
    }
    return header_error(name, element, "has no 'vertex_indices' list");
}

// The edge element's vertex1 and vertex2, when both are integer scalars.
void find_edge_ends(const PlyHeader& header, PlyRoles& roles) {
    const PlyElement* edge = header.find("edge");
    if (edge == nullptr)
        return;
    std::array<int, 2> ends{edge->find("vertex1"), edge->find("vertex2")};
    for (const int end : ends) {
        if (end == k_no_property)
            return;
        const PlyProperty& property = edge->properties[static_cast<std::size_t>(end)];
        if (property.is_list || !ply_type_is_integer(property.type))
            return;
    }
    roles.edge = edge;
    roles.edge_ends = ends;
}

// Positions and indices first, then every other vertex and face property the plan can use.
// Faces that triangle strips add have no face record, so with strips face properties stay
// unread.
void plan_attributes(const PlyHeader& header, PlyRoles& roles) {
    PlyAttributePlan plan;
    plan.vertex.resize(roles.vertex->properties.size());
    for (const int axis : roles.xyz)
        plan.vertex[static_cast<std::size_t>(axis)].use = PropertyUse::position;
    const PlyElement* face = header.find("face");
    if (face != nullptr) {
        plan.face.resize(face->properties.size());
        plan.face[static_cast<std::size_t>(roles.face_list)].use = PropertyUse::indices;
    }
    const PlyElement* strips = header.find("tristrips");
    const bool face_values = strips == nullptr || strips->count == 0;
    roles.plan = plan_ply_attributes(header, *roles.vertex, face, std::move(plan), face_values);
}

Result<PlyRoles> find_roles(const PlyHeader& header, const std::string& name) {
    PlyRoles roles;
    roles.vertex = header.find("vertex");
    if (roles.vertex == nullptr) {
        return file_error(ErrorCode::parse_error, name, "the PLY header has no 'vertex' element");
    }
    static constexpr const char* k_axes[] = {"x", "y", "z"};
    for (std::size_t axis = 0; axis < 3; ++axis) {
        const int index = roles.vertex->find(k_axes[axis]);
        if (index == k_no_property) {
            return header_error(name, *roles.vertex,
                                std::string("has no property '") + k_axes[axis] + "'");
        }
        if (roles.vertex->properties[static_cast<std::size_t>(index)].is_list) {
            return header_error(name, *roles.vertex,
                                std::string("'") + k_axes[axis] + "' must be a scalar");
        }
        roles.xyz[axis] = index;
    }
    if (const PlyElement* face = header.find("face")) {
        PMC_TRY_ASSIGN(roles.face_list,
                       find_index_list(*face, name, {"vertex_indices", "vertex_index"}));
    }
    if (const PlyElement* strips = header.find("tristrips")) {
        PMC_TRY_ASSIGN(roles.strip_list, find_index_list(*strips, name, {"vertex_indices"}));
    }
    find_edge_ends(header, roles);
    if (roles.vertex->count > k_max_vertices) {
        return Error(line_error(ErrorCode::limit_exceeded, name, roles.vertex->header_line,
                                "more vertices than pmc supports (2^32 - 1)"));
    }
    plan_attributes(header, roles);
    return roles;
}

// Whether property `index` of `element` is one the reader keeps.
bool is_kept(const PlyElement& element, int index, const PlyRoles& roles) {
    const auto j = static_cast<std::size_t>(index);
    if (&element == roles.vertex)
        return roles.plan.vertex[j].use != PropertyUse::skip;
    if (element.name == "face")
        return roles.plan.face[j].use != PropertyUse::skip;
    if (element.name == "tristrips")
        return index == roles.strip_list;
    if (&element == roles.edge) {
        return index == roles.edge_ends[0] || index == roles.edge_ends[1];
    }
    return false;
}

std::string type_text(const PlyProperty& property) {
    if (!property.is_list)
        return ply_type_name(property.type);
    return std::string("list ") + ply_type_name(property.count_type) + " " +
           ply_type_name(property.type);
}

void note_not_kept(const PlyHeader& header, const PlyRoles& roles, NotKeptTally& not_kept) {
    for (const PlyElement& element : header.elements) {
        if (element.count == 0)
            continue;  // holds nothing
        const bool read = &element == roles.vertex || element.name == "face" ||
                          element.name == "tristrips" || &element == roles.edge;
        if (!read) {
            not_kept.note("PLY element " + printable(element.name), "", element.count,
                          CountUnit::records);
            continue;
        }
        for (std::size_t j = 0; j < element.properties.size(); ++j) {
            const PlyProperty& property = element.properties[j];
            if (is_kept(element, static_cast<int>(j), roles))
                continue;
            // Names are escaped: an item is one line wherever it is shown or stored.
            not_kept.note(
                "PLY " + printable(element.name) + " property " + printable(property.name),
                type_text(property), 0, CountUnit::none);
        }
    }
}

template <class Source>
class PlyBodyReader {
  public:
    PlyBodyReader(Source& source, const PlyHeader& header, const PlyRoles& roles, Mesh& mesh)
        : m_source(source), m_header(header), m_roles(roles), m_mesh(mesh) {}

    Status read() {
        for (const PlyElement& element : m_header.elements) {
            if (&element == m_roles.vertex) {
                PMC_TRY(read_vertices(element));
            } else if (element.name == "face") {
                PMC_TRY(read_polygons(element, m_roles.face_list));
            } else if (element.name == "tristrips") {
                PMC_TRY(read_polygons(element, m_roles.strip_list));
            } else if (&element == m_roles.edge) {
                PMC_TRY(read_edges(element));
            } else {
                PMC_TRY(skip_element(element));
            }
        }
        return m_source.end_body();
    }

  private:
    Status read_vertices(const PlyElement& element) {
        static constexpr const char* k_what[] = {"coordinate x", "coordinate y", "coordinate z"};
        for (std::uint64_t i = 0; i < element.count; ++i) {
            const RecordRef record{&element, i};
            PMC_TRY(m_source.begin_record(record));
            Vec3d p{};
            for (std::size_t j = 0; j < element.properties.size(); ++j) {
                const PlyProperty& property = element.properties[j];
                const PropertyRole& role = m_roles.plan.vertex[j];
                if (role.use == PropertyUse::value) {
                    PMC_TRY(read_value(record, property, role));
                    continue;
                }
                const int axis = axis_of(static_cast<int>(j));
                if (axis == k_no_property) {
                    PMC_TRY(skip_property(record, property));
                    continue;
                }
                const auto a = static_cast<std::size_t>(axis);
                PMC_TRY(m_source.read_real(record, property.type, k_what[a], p[a]));
            }
            if (!is_finite(p)) {
                return m_source.error(ErrorCode::invalid_mesh, record, coordinate_problem(p));
            }
            PMC_TRY(m_source.end_record(record));
            m_mesh.positions.push_back(p);
        }
        return {};
    }

    int axis_of(int property) const {
        for (int axis = 0; axis < 3; ++axis) {
            if (m_roles.xyz[static_cast<std::size_t>(axis)] == property)
                return axis;
        }
        return k_no_property;
    }

    // Faces (one polygon per record) and triangle strips share the record walk.
    Status read_polygons(const PlyElement& element, int list) {
        const bool strips = element.name == "tristrips";
        for (std::uint64_t i = 0; i < element.count; ++i) {
            const RecordRef record{&element, i};
            PMC_TRY(m_source.begin_record(record));
            for (std::size_t j = 0; j < element.properties.size(); ++j) {
                const PlyProperty& property = element.properties[j];
                const PropertyUse use = strips ? PropertyUse::skip : m_roles.plan.face[j].use;
                if (static_cast<int>(j) == list && strips) {
                    PMC_TRY(read_strip(record, property));
                } else if (static_cast<int>(j) == list) {
                    PMC_TRY(read_face(record, property));
                } else if (use == PropertyUse::value) {
                    PMC_TRY(read_value(record, property, m_roles.plan.face[j]));
                } else if (use == PropertyUse::corner_list) {
                    PMC_TRY(read_corner_list(record, property, m_roles.plan.face[j]));
                } else {
                    PMC_TRY(skip_property(record, property));
                }
            }
            PMC_TRY(m_source.end_record(record));
            if (!strips)
                PMC_TRY(finish_corners(record));
        }
        return {};
    }

    // One value of a vertex or face attribute: component role.component of row record.index.
    Status read_value(const RecordRef& record, const PlyProperty& property,
                      const PropertyRole& role) {
        MeshAttribute& attribute = m_mesh.attributes[role.slot];
        double value = 0.0;
        PMC_TRY(read_attribute_value(record, property, attribute.type, value));
        attribute.values[record.index * attribute.components + role.component] = value;
        return {};
    }

    // A value as `type` holds it, refused unless finite (as a coordinate is).
    Status read_attribute_value(const RecordRef& record, const PlyProperty& property,
                                ScalarType type, double& value) {
        PMC_TRY(m_source.read_real(record, property.type, property.name, value));
        value = held_value(value, type);
        if (!std::isfinite(value)) {
            return m_source.error(ErrorCode::invalid_mesh, record,
                                  value_problem(property.name, value));
        }
        return {};
    }

    // A corner attribute's list: its rows are appended, finish_corners() checks their count
    // against the face's degree once the whole record is read (the list may come first).
    Status read_corner_list(const RecordRef& record, const PlyProperty& property,
                            const PropertyRole& role) {
        MeshAttribute& attribute = m_mesh.attributes[role.slot];
        std::uint64_t count = 0;
        PMC_TRY(read_count(record, property, count));
        for (std::uint64_t k = 0; k < count; ++k) {
            double value = 0.0;
            PMC_TRY(read_attribute_value(record, property, attribute.type, value));
            attribute.values.push_back(value);
        }
        m_corner_items.resize(m_mesh.attributes.size());
        m_corner_items[role.slot] = count;
        return {};
    }

    Status finish_corners(const RecordRef& record) {
        const std::size_t face = m_mesh.face_count() - 1;
        const std::size_t degree = m_mesh.face_degree(face);
        for (std::uint32_t slot = 0; slot < m_corner_items.size(); ++slot) {
            MeshAttribute& attribute = m_mesh.attributes[slot];
            if (attribute.scope != AttributeScope::corner)
                continue;
            const std::uint64_t count = m_corner_items[slot];
            m_corner_items[slot] = 0;
            if (count != 0 && count != degree * attribute.components) {
                return m_source.error(
                    ErrorCode::invalid_mesh, record,
                    "list " + printable(attribute.name) + " has " + std::to_string(count) +
                        " values, expected " + std::to_string(degree * attribute.components) +
                        " (" + std::to_string(attribute.components) + " per corner) or none");
            }
            const std::size_t first_row = attribute.rows() - (count == 0 ? 0 : degree);
            for (std::size_t k = 0; k < degree; ++k) {
                attribute.corners.push_back(count == 0 ? MeshAttribute::k_no_row
                                                       : static_cast<std::uint32_t>(first_row + k));
            }
        }
        return {};
    }

    Status read_count(const RecordRef& record, const PlyProperty& list, std::uint64_t& count) {
        std::int64_t value = 0;
        PMC_TRY(m_source.read_integer(record, list.count_type, "the list count", value));
        if (value < 0) {
            return m_source.error(ErrorCode::parse_error, record,
                                  "negative list count " + std::to_string(value));
        }
        count = static_cast<std::uint64_t>(value);
        if constexpr (std::is_same_v<Source, BinaryPlySource>) {
            // The whole list must be there before any of it is read or stored.
            PMC_TRY(m_source.require_items(record, list.type, count, "the list"));
        }
        return {};
    }

    Status read_index(const RecordRef& record, PlyType type, std::int64_t& index) {
        if constexpr (std::is_same_v<Source, BinaryPlySource>) {
            index = m_source.load_integer(type);  // read_count checked the list's bytes
            return {};
        } else {
            return m_source.read_integer(record, type, "a vertex index", index);
        }
    }

    Status check_index(const RecordRef& record, std::int64_t index) {
        if (index < 0 || static_cast<std::uint64_t>(index) >= m_roles.vertex->count) {
            return m_source.error(ErrorCode::invalid_mesh, record,
                                  "vertex index " + std::to_string(index) + " is out of range (" +
                                      std::to_string(m_roles.vertex->count) + " vertices)");
        }
        return {};
    }

    Status reserve_indices(const RecordRef& record, std::uint64_t more) {
        if (more > k_max_face_indices - m_mesh.face_indices.size()) {
            return m_source.error(ErrorCode::limit_exceeded, record,
                                  "more face indices than pmc supports (2^32 - 1)");
        }
        return {};
    }

    Status read_face(const RecordRef& record, const PlyProperty& list) {
        std::uint64_t degree = 0;
        PMC_TRY(read_count(record, list, degree));
        PMC_TRY(reserve_indices(record, degree));
        for (std::uint64_t k = 0; k < degree; ++k) {
            std::int64_t index = 0;
            PMC_TRY(read_index(record, list.type, index));
            PMC_TRY(check_index(record, index));
            m_mesh.face_indices.push_back(static_cast<std::uint32_t>(index));
        }
        m_mesh.face_offsets.push_back(static_cast<std::uint32_t>(m_mesh.face_indices.size()));
        return {};
    }

    // One two-vertex line per record: vertex1, vertex2 (integer scalars, find_edge_ends).
    Status read_edges(const PlyElement& element) {
        for (std::uint64_t i = 0; i < element.count; ++i) {
            const RecordRef record{&element, i};
            PMC_TRY(m_source.begin_record(record));
            std::array<std::uint32_t, 2> ends{};
            for (std::size_t j = 0; j < element.properties.size(); ++j) {
                const PlyProperty& property = element.properties[j];
                const int end = static_cast<int>(j) == m_roles.edge_ends[0]   ? 0
                                : static_cast<int>(j) == m_roles.edge_ends[1] ? 1
                                                                              : k_no_property;
                if (end == k_no_property) {
                    PMC_TRY(skip_property(record, property));
                    continue;
                }
                std::int64_t index = 0;
                PMC_TRY(m_source.read_integer(record, property.type, "a vertex index", index));
                PMC_TRY(check_index(record, index));
                ends[static_cast<std::size_t>(end)] = static_cast<std::uint32_t>(index);
            }
            PMC_TRY(m_source.end_record(record));
            if (m_mesh.line_indices.size() > k_max_face_indices - 2) {
                return m_source.error(ErrorCode::limit_exceeded, record,
                                      "more line indices than pmc supports (2^32 - 1)");
            }
            m_mesh.add_line(ends);
        }
        return {};
    }

    static std::int64_t strip_restart(PlyType type) {
        switch (type) {
            case PlyType::uint8:
                return 0xff;
            case PlyType::uint16:
                return 0xffff;
            case PlyType::uint32:
                return 0xffffffff;
            default:
                return -1;
        }
    }

    Status read_strip(const RecordRef& record, const PlyProperty& list) {
        std::uint64_t count = 0;
        PMC_TRY(read_count(record, list, count));
        const std::int64_t restart = strip_restart(list.type);
        std::uint32_t a = 0;
        std::uint32_t b = 0;
        std::uint64_t length = 0;  // vertices in the current strip so far
        for (std::uint64_t k = 0; k < count; ++k) {
            std::int64_t index = 0;
            PMC_TRY(read_index(record, list.type, index));
            if (index == restart) {
                length = 0;
                continue;
            }
            PMC_TRY(check_index(record, index));
            const auto c = static_cast<std::uint32_t>(index);
            if (length >= 2 && a != b && b != c && a != c) {
                PMC_TRY(reserve_indices(record, 3));
                const bool odd = (length - 2) % 2 == 1;
                m_mesh.add_face({odd ? b : a, odd ? a : b, c});
            }
            a = b;
            b = c;
            ++length;
        }
        return {};
    }

    Status skip_property(const RecordRef& record, const PlyProperty& property) {
        if (!property.is_list)
            return m_source.skip_value(record, property.type);
        std::int64_t count = 0;
        PMC_TRY(m_source.read_integer(record, property.count_type, "a list count", count));
        if (count < 0) {
            return m_source.error(ErrorCode::parse_error, record,
                                  "negative list count " + std::to_string(count));
        }
        return m_source.skip_items(record, property.type, static_cast<std::uint64_t>(count));
    }

    Status skip_element(const PlyElement& element) {
        if (element.properties.empty())
            return {};  // records of zero bytes
        if constexpr (std::is_same_v<Source, BinaryPlySource>) {
            if (const std::size_t bytes = element.fixed_record_bytes(); bytes != 0) {
                return m_source.skip_records(RecordRef{&element, 0}, element.count, bytes);
            }
        }
        for (std::uint64_t i = 0; i < element.count; ++i) {
            const RecordRef record{&element, i};
            PMC_TRY(m_source.begin_record(record));
            for (const PlyProperty& property : element.properties) {
                PMC_TRY(skip_property(record, property));
            }
            PMC_TRY(m_source.end_record(record));
        }
        return {};
    }

    Source& m_source;
    const PlyHeader& m_header;
    const PlyRoles& m_roles;
    Mesh& m_mesh;
    std::vector<std::uint64_t> m_corner_items;  // per attribute: the current record's list size
};

// The attributes the plan found, with room for one row per vertex or face.
void prepare_attributes(const PlyHeader& header, const PlyRoles& roles, Mesh& mesh) {
    mesh.attributes = roles.plan.attributes;
    mesh.metadata = roles.plan.metadata;
    const PlyElement* face = header.find("face");
    for (MeshAttribute& attribute : mesh.attributes) {
        if (attribute.scope == AttributeScope::vertex) {
            attribute.values.resize(roles.vertex->count * attribute.components);
        } else if (attribute.scope == AttributeScope::face) {
            attribute.values.resize(face->count * attribute.components);
        }
    }
}

// Every label value names one of its labels (pmc-label comments) or is -1.
Status check_labels(const Mesh& mesh, const std::string& name) {
    for (const MeshAttribute& attribute : mesh.attributes) {
        if (attribute.meaning != AttributeMeaning::label)
            continue;
        for (std::size_t f = 0; f < attribute.values.size(); ++f) {
            const double value = attribute.values[f];
            if (value < -1.0 || value >= static_cast<double>(attribute.labels.size())) {
                return file_error(ErrorCode::invalid_mesh, name,
                                  "face " + std::to_string(f) + ": " + printable(attribute.name) +
                                      " value " + std::to_string(static_cast<std::int64_t>(value)) +
                                      " names no label (" +
                                      std::to_string(attribute.labels.size()) + " labels)");
            }
        }
    }
    return {};
}

template <class Source>
Status read_body(Source& source, const PlyHeader& header, const PlyRoles& roles, Mesh& mesh) {
    PlyBodyReader<Source> reader(source, header, roles, mesh);
    return reader.read();
}

}  // namespace

Result<Mesh> parse_ply(std::string_view bytes, const std::string& name, NotKeptTally& not_kept) {
    PMC_TRY_ASSIGN(const PlyHeader header, parse_ply_header(bytes, name));
    PMC_TRY_ASSIGN(const PlyRoles roles, find_roles(header, name));
    const std::string_view body = bytes.substr(header.body_offset);
    Mesh mesh;
    // The header parser checked that the body can hold every declared record.
    prepare_attributes(header, roles, mesh);
    mesh.positions.reserve(roles.vertex->count);
    if (const PlyElement* face = header.find("face")) {
        mesh.face_offsets.reserve(face->count + 1);
        mesh.face_indices.reserve(bounded_reserve(face->count * 3, body.size(), 2));
    }
    if (header.encoding == PlyEncoding::ascii) {
        AsciiPlySource source(body, header.body_first_line, name);
        PMC_TRY(read_body(source, header, roles, mesh));
    } else {
        BinaryPlySource source(body, header.encoding == PlyEncoding::binary_big_endian, name);
        PMC_TRY(read_body(source, header, roles, mesh));
    }
    PMC_TRY(check_labels(mesh, name));
    note_not_kept(header, roles, not_kept);
    return mesh;
}

}  // namespace pmc::io::detail

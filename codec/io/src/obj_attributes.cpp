#include "obj_attributes.hpp"

#include <algorithm>

namespace pmc::io::detail {

std::optional<ObjLabel> obj_label_of(std::string_view keyword) {
    for (std::size_t i = 0; i < k_obj_label_keywords.size(); ++i) {
        if (k_obj_label_keywords[i] == keyword)
            return static_cast<ObjLabel>(i);
    }
    return std::nullopt;
}

void ObjAttributes::add_texcoord(const std::array<double, 3>& uvw, int count) {
    m_texcoords.insert(m_texcoords.end(), uvw.begin(), uvw.end());
    m_texcoord_components = std::max(m_texcoord_components, count);
}

void ObjAttributes::add_normal(const Vec3d& normal) {
    m_normals.insert(m_normals.end(), normal.begin(), normal.end());
}

void ObjAttributes::add_vertex_colour(const Vec3d& rgb) {
    m_colours.insert(m_colours.end(), rgb.begin(), rgb.end());
}

void ObjAttributes::add_label_statement(ObjLabel label, std::string_view text) {
    LabelState& state = m_labels[static_cast<std::size_t>(label)];
    ++state.statements;
    const auto found = std::find(state.labels.begin(), state.labels.end(), text);
    state.current = static_cast<double>(found - state.labels.begin());
    if (found == state.labels.end())
        state.labels.emplace_back(text);
}

void ObjAttributes::add_metadata(std::string_view keyword, std::string_view text) {
    m_metadata.push_back(MetadataLine{std::string(keyword), std::string(text)});
}

void ObjAttributes::CornerRows::add(std::size_t corner, std::uint32_t row) {
    if (!used) {
        if (row == MeshAttribute::k_no_row)
            return;
        used = true;
        rows.assign(corner, MeshAttribute::k_no_row);
    }
    rows.push_back(row);
}

void ObjAttributes::add_corner(std::size_t corner, std::uint32_t texcoord, std::uint32_t normal) {
    m_texcoord_rows.add(corner, texcoord);
    m_normal_rows.add(corner, normal);
}

void ObjAttributes::end_face(std::size_t face) {
    for (LabelState& state : m_labels) {
        if (!state.used && state.current >= 0.0) {
            state.used = true;
            state.values.assign(face, -1.0);
        }
        if (state.used)
            state.values.push_back(state.current);
    }
}

namespace {

MeshAttribute corner_attribute(const char* name, AttributeMeaning meaning,
                               std::uint32_t components) {
    MeshAttribute attribute;
    attribute.name = name;
    attribute.meaning = meaning;
    attribute.scope = AttributeScope::corner;
    attribute.type = ScalarType::f32;
    attribute.components = components;
    return attribute;
}

// The rows of `table` (3 values each) cut to their first `components`.
std::vector<double> narrowed(const std::vector<double>& table, std::uint32_t components) {
    std::vector<double> values;
    values.reserve(table.size() / 3 * components);
    for (std::size_t r = 0; r < table.size(); r += 3)
        values.insert(values.end(), table.begin() + r, table.begin() + r + components);
    return values;
}

std::uint64_t corners_with_rows(const std::vector<std::uint32_t>& rows) {
    return static_cast<std::uint64_t>(
        std::count_if(rows.begin(), rows.end(),
                      [](std::uint32_t row) { return row != MeshAttribute::k_no_row; }));
}

// The words and shape of a vt or vn table.
struct TableKind {
    const char* name;  // "vt", "vn"
    AttributeMeaning meaning;
    const char* what;      // its not-kept item when no face uses it
    const char* dangling;  // ... when faces name rows of a table the file does not have
    const char* form;      // the corner form, for the item's detail
};

constexpr TableKind k_texcoord_table{"vt", AttributeMeaning::texcoord, "OBJ texture coordinates",
                                     "OBJ texture indices naming no vt line (the file has none)",
                                     "f v/vt"};
constexpr TableKind k_normal_table{"vn", AttributeMeaning::normal, "OBJ normals",
                                   "OBJ normal indices naming no vn line (the file has none)",
                                   "f v//vn"};

// The table as a corner attribute when some face corner names a row of it; else noted.
void finish_table(const TableKind& kind, std::vector<double> values, std::uint64_t rows,
                  std::uint32_t components, std::vector<std::uint32_t> corners, bool used,
                  Mesh& mesh, NotKeptTally& not_kept) {
    if (used && rows == 0) {
        not_kept.note(kind.dangling, kind.form, corners_with_rows(corners), CountUnit::corners);
        return;
    }
    if (!used) {
        not_kept.note(kind.what, kind.name, rows, CountUnit::lines);
        return;
    }
    MeshAttribute table = corner_attribute(kind.name, kind.meaning, components);
    table.values = std::move(values);
    table.corners = std::move(corners);
    table.corners.resize(mesh.face_indices.size(), MeshAttribute::k_no_row);
    mesh.attributes.push_back(std::move(table));
}

}  // namespace

void ObjAttributes::finish(Mesh& mesh, NotKeptTally& not_kept) {
    if (!m_colours.empty() && m_colours.size() == mesh.vertex_count() * 3) {
        MeshAttribute colour;
        colour.name = "v colour";
        colour.meaning = AttributeMeaning::colour;
        colour.type = ScalarType::f32;
        colour.components = 3;
        colour.values = std::move(m_colours);
        mesh.attributes.push_back(std::move(colour));
    } else {
        not_kept.note("OBJ vertex colours", "v x y z r g b", m_colours.size() / 3,
                      CountUnit::vertices);
    }
    const auto components = static_cast<std::uint32_t>(std::max(m_texcoord_components, 2));
    finish_table(k_texcoord_table, narrowed(m_texcoords, components), texcoord_count(), components,
                 std::move(m_texcoord_rows.rows), m_texcoord_rows.used, mesh, not_kept);
    finish_table(k_normal_table, std::move(m_normals), normal_count(), 3,
                 std::move(m_normal_rows.rows), m_normal_rows.used, mesh, not_kept);
    finish_labels(mesh, not_kept);
    mesh.metadata = std::move(m_metadata);
}

void ObjAttributes::finish_labels(Mesh& mesh, NotKeptTally& not_kept) {
    static constexpr const char* k_what[] = {"OBJ material assignments", "OBJ groups",
                                             "OBJ object names", "OBJ smoothing groups"};
    for (std::size_t i = 0; i < m_labels.size(); ++i) {
        LabelState& state = m_labels[i];
        if (!state.used) {
            not_kept.note(k_what[i], k_obj_label_keywords[i], state.statements, CountUnit::lines);
            continue;
        }
        MeshAttribute label;
        label.name = std::string(k_obj_label_keywords[i]);
        label.meaning = AttributeMeaning::label;
        label.scope = AttributeScope::face;
        label.type = ScalarType::i32;
        label.values = std::move(state.values);
        label.labels = std::move(state.labels);
        mesh.attributes.push_back(std::move(label));
    }
}

}  // namespace pmc::io::detail

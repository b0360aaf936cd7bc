#include "attribute_layout.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>

#include "byte_io.hpp"
#include "face_cycles.hpp"

namespace pmc::codec {
namespace {

constexpr std::uint32_t k_none = std::numeric_limits<std::uint32_t>::max();
// A corner or face attribute that changes across more than 1 / k_seam_share_divisor of the
// edges is coded for the last LOD only (see the header).
constexpr std::uint64_t k_seam_share_divisor = 4;

Error corrupt_part(const std::string& what) {
    return make_error(ErrorCode::corrupt_stream, "attributes: " + what);
}

struct CornerFrame {
    std::vector<std::uint32_t> next;  // the corner after each within its face
    std::vector<std::uint32_t> face;  // the face of each corner
};

CornerFrame corner_frame(const Mesh& mesh) {
    CornerFrame c;
    c.next.resize(mesh.face_indices.size());
    c.face.resize(mesh.face_indices.size());
    for (std::uint32_t f = 0; f < mesh.face_count(); ++f) {
        const std::uint32_t begin = mesh.face_offsets[f], end = mesh.face_offsets[f + 1];
        for (std::uint32_t i = begin; i < end; ++i) {
            c.next[i] = i + 1 < end ? i + 1 : begin;
            c.face[i] = f;
        }
    }
    return c;
}

// Corner pairs of the edges exactly two faces use, as the cut's surface will likely join them
// (surface_cut.hpp: faces of fewer than 3 vertices, with a vertex twice, or repeating an earlier
// face's vertices are left out, and orientation may flip a face): a runs u -> v; b runs v -> u,
// or u -> v when `same` (its face runs the same way). What decides which attributes are
// progressive, and whether a 2-manifold input has seams (for which these are its edges).
struct CornerPair {
    std::uint32_t a, b;
    bool same;
};

std::vector<CornerPair> joinable_pairs(const Mesh& mesh, const CornerFrame& frame) {
    std::set<std::vector<std::uint32_t>> seen;  // faces' sorted vertices
    std::vector<std::uint32_t> sorted;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> uses;
    for (std::uint32_t f = 0; f < mesh.face_count(); ++f) {
        const std::span<const std::uint32_t> face = mesh.face(f);
        sorted.assign(face.begin(), face.end());
        std::sort(sorted.begin(), sorted.end());
        if (face.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end() ||
            !seen.insert(sorted).second)
            continue;
        for (std::uint32_t i = mesh.face_offsets[f]; i < mesh.face_offsets[f + 1]; ++i) {
            const std::uint64_t u = mesh.face_indices[i], v = mesh.face_indices[frame.next[i]];
            uses.emplace_back(u < v ? (u << 32 | v) : (v << 32 | u), i);
        }
    }
    std::sort(uses.begin(), uses.end());
    std::vector<CornerPair> pairs;
    for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i + 1;
        while (j < uses.size() && uses[j].first == uses[i].first)
            ++j;
        if (j - i == 2) {
            const std::uint32_t a = uses[i].second, b = uses[i + 1].second;
            pairs.push_back({a, b, mesh.face_indices[a] == mesh.face_indices[b]});
        }
        i = j;
    }
    return pairs;
}

// The codes of `a` at an input corner (a corner attribute's row there, the face's row, the
// vertex's row), appended to `codes`.
void corner_codes(const MeshAttribute& a, const AttributePlan& p, const Mesh& mesh,
                  const CornerFrame& frame, std::uint32_t corner,
                  std::vector<std::uint32_t>& codes) {
    switch (a.scope) {
        case AttributeScope::vertex:
            row_codes(p, a.row(mesh.face_indices[corner]), true, codes);
            return;
        case AttributeScope::face:
            row_codes(p, a.row(frame.face[corner]), true, codes);
            return;
        case AttributeScope::corner: {
            const std::uint32_t r = a.corners[corner];
            if (r == MeshAttribute::k_no_row)
                row_codes(p, {}, false, codes);
            else
                row_codes(p, a.row(r), true, codes);
            return;
        }
    }
}

// Rows of codes as hash keys (FNV-1a over the codes).
struct CodesHash {
    std::size_t operator()(const std::vector<std::uint32_t>& codes) const {
        std::uint64_t h = 1469598103934665603ull;
        for (const std::uint32_t c : codes)
            h = (h ^ c) * 1099511628211ull;
        return static_cast<std::size_t>(h);
    }
};
using CodesMap = std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, CodesHash>;

// Numbers distinct rows of codes.
class KeyTable {
  public:
    std::uint32_t id(const std::vector<std::uint32_t>& codes) {
        return m_ids.emplace(codes, static_cast<std::uint32_t>(m_ids.size())).first->second;
    }

  private:
    CodesMap m_ids;
};

// One key per corner for the attributes `chosen` picks (equal keys: equal codes).
template <typename Chosen>
std::vector<std::uint32_t> corner_keys(const Mesh& mesh, const CornerFrame& frame,
                                       std::span<const AttributePlan> plans, Chosen chosen) {
    std::vector<std::uint32_t> keys(mesh.face_indices.size());
    KeyTable table;
    std::vector<std::uint32_t> codes;
    for (std::uint32_t c = 0; c < keys.size(); ++c) {
        codes.clear();
        for (std::size_t i = 0; i < plans.size(); ++i) {
            if (chosen(i))
                corner_codes(mesh.attributes[i], plans[i], mesh, frame, c, codes);
        }
        keys[c] = table.id(codes);
    }
    return keys;
}

std::uint64_t count_seams(std::span<const CornerPair> pairs, const CornerFrame& frame,
                          std::span<const std::uint32_t> keys) {
    std::uint64_t seams = 0;
    for (const auto& [a, b, same] : pairs) {
        // The corners of both faces at u, then at v.
        const std::uint32_t bu = same ? b : frame.next[b], bv = same ? frame.next[b] : b;
        seams += keys[a] != keys[bu] || keys[frame.next[a]] != keys[bv] ? 1 : 0;
    }
    return seams;
}

bool is_on_faces(const AttributePlan& p) {
    return p.info.scope != AttributeScope::vertex;
}

// Whether the restore LOD codes rows of `p` for surface faces (last-LOD-only) or for the loose
// and repeated faces only (a progressive corner or face attribute); vertex attributes: neither.
bool codes_surface_faces(const AttributePlan& p) {
    return !p.info.progressive;
}
bool codes_other_faces(const AttributePlan& p) {
    return is_on_faces(p);
}

// The faces whose rows the restore LOD codes, in the order both sides know (see the header):
// each face (input face on the encoder's side, output face on the decoder's) and whether its
// corners start at its lowest output vertex.
struct ExplicitFace {
    std::uint32_t face;
    bool rotate;
};

// The corner of `face` (over `numbers`, output vertex numbers) that the restore LOD's rows
// start from.
std::uint32_t first_corner(std::span<const std::uint32_t> face, bool rotate,
                           std::span<const std::uint32_t> numbers) {
    if (!rotate)
        return 0;
    std::uint32_t best = 0;
    for (std::uint32_t k = 1; k < face.size(); ++k) {
        if (numbers[face[k]] < numbers[face[best]])
            best = k;
    }
    return best;
}

// A normal's explicit rows are predicted by their face's own normal (Newell's, over the positions
// the decoder outputs, from the face's first corner in the chunk's order, so both sides add the
// same terms in the same order); other attributes' by the row before.
bool predicted_by_geometry(const AttributePlan& p) {
    return p.info.coding == AttributeCoding::octahedral;
}

template <typename Position>
void face_normal_codes(const AttributePlan& p, std::span<const std::uint32_t> face,
                       std::uint32_t start, Position position, std::vector<std::uint32_t>& codes) {
    double n[3] = {0, 0, 0};
    const std::size_t degree = face.size();
    for (std::size_t j = 0; j < degree; ++j) {
        const Vec3d& a = position(face[(start + j) % degree]);
        const Vec3d& b = position(face[(start + j + 1) % degree]);
        n[0] += (a[1] - b[1]) * (a[2] + b[2]);
        n[1] += (a[2] - b[2]) * (a[0] + b[0]);
        n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    row_codes(p, n, true, codes);
}

// A corner attribute's explicit rows are predicted by the row last coded at the same output
// vertex (a vertex's corners mostly agree; seams aside), the first at a vertex by the row before.
class SameVertexReferences {
  public:
    explicit SameVertexReferences(std::size_t vertices) : m_last(vertices, k_previous_row) {}
    void add(std::uint32_t output_vertex, bool first_in_face) {
        references.push_back(first_in_face ? m_last[output_vertex] : k_previous_row);
        m_last[output_vertex] = static_cast<std::uint32_t>(references.size() - 1);
    }
    std::vector<std::uint32_t> references;

  private:
    std::vector<std::uint32_t> m_last;
};

// The progressive attributes' first channel in a surface row, per plan.
std::vector<std::uint32_t> channel_offsets(std::span<const AttributePlan> plans) {
    std::vector<std::uint32_t> offsets;
    std::uint32_t at = 0;
    for (const AttributePlan& p : plans) {
        offsets.push_back(at);
        if (p.info.progressive)
            at += p.channels();
    }
    return offsets;
}

// Collects one attribute's rows (vertex and face scope) or corners (corner scope, rows made of
// the distinct codes) from codes, checking each.
class AttributeBuilder {
  public:
    explicit AttributeBuilder(const AttributePlan& plan)
        : m_plan(plan), m_attribute(empty_attribute(plan)) {}

    Status add(std::span<const std::uint32_t> codes) {
        if (!codes_in_range(m_plan, codes))
            return corrupt_part("attribute " + m_plan.info.name + " has a value out of range");
        if (m_plan.info.scope != AttributeScope::corner) {
            (void)row_values(m_plan, codes, m_row);
            m_attribute.values.insert(m_attribute.values.end(), m_row.begin(), m_row.end());
            return {};
        }
        std::vector<std::uint32_t> key(codes.begin(), codes.end());
        auto [it, added] =
            m_rows.emplace(std::move(key), static_cast<std::uint32_t>(m_rows.size()));
        if (added) {
            if (!row_values(m_plan, codes, m_row)) {
                m_no_row = it->second;
                m_attribute.values.insert(m_attribute.values.end(), m_plan.info.components, 0);
            } else {
                m_attribute.values.insert(m_attribute.values.end(), m_row.begin(), m_row.end());
            }
        }
        m_attribute.corners.push_back(it->second == m_no_row ? MeshAttribute::k_no_row
                                                             : it->second);
        return {};
    }

    // A corner whose codes are those of decoded vertex `vertex`: looked up once per vertex.
    Status add_corner_of(std::uint32_t vertex, std::span<const std::uint32_t> codes) {
        if (vertex >= m_vertex_corner.size())
            m_vertex_corner.resize(vertex + 1, k_none);
        if (m_vertex_corner[vertex] != k_none) {
            m_attribute.corners.push_back(m_vertex_corner[vertex]);
            return {};
        }
        PMC_TRY(add(codes));
        m_vertex_corner[vertex] = m_attribute.corners.back();
        return {};
    }

    // The attribute; a placeholder row made for "no row" is dropped (rows after it renumbered).
    MeshAttribute take() {
        if (m_no_row != k_none) {
            const std::uint32_t n = m_attribute.components;
            m_attribute.values.erase(m_attribute.values.begin() + std::size_t{m_no_row} * n,
                                     m_attribute.values.begin() + std::size_t{m_no_row + 1} * n);
            for (std::uint32_t& r : m_attribute.corners) {
                if (r != MeshAttribute::k_no_row && r > m_no_row)
                    --r;
            }
        }
        return std::move(m_attribute);
    }

  private:
    const AttributePlan& m_plan;
    MeshAttribute m_attribute;
    CodesMap m_rows;
    std::vector<std::uint32_t> m_vertex_corner;  // add_corner_of(): each vertex's corner row
    std::vector<double> m_row;
    std::uint32_t m_no_row = k_none;
};

// A progressive attribute's codes within a surface row.
std::span<const std::uint32_t> slice(const CodeRows& rows, std::uint32_t row, std::uint32_t offset,
                                     const AttributePlan& p) {
    return rows.row(row).subspan(offset, p.channels());
}

}  // namespace

Result<AttributeLayout> lay_out_attributes(const Mesh& input, const EncodeOptions& options) {
    AttributeLayout layout;
    PMC_TRY_ASSIGN(layout.plans, plan_attributes(input, options));
    if (layout.plans.empty())
        return layout;
    const CornerFrame frame = corner_frame(input);
    const auto pairs = joinable_pairs(input, frame);
    bool seams = false, on_faces = false;
    for (std::size_t i = 0; i < layout.plans.size(); ++i) {
        AttributePlan& p = layout.plans[i];
        if (!is_on_faces(p))
            continue;
        const std::vector<std::uint32_t> keys =
            corner_keys(input, frame, layout.plans, [&](std::size_t j) { return j == i; });
        const std::uint64_t cut = count_seams(pairs, frame, keys);
        p.info.progressive = cut * k_seam_share_divisor <= pairs.size();
        seams = seams || (p.info.progressive && cut > 0);
        on_faces = on_faces || p.info.progressive;
        layout.needs_restore = layout.needs_restore || !p.info.progressive;
    }
    layout.seams = seams;
    if (on_faces) {
        layout.corner_keys = corner_keys(input, frame, layout.plans, [&](std::size_t j) {
            return is_on_faces(layout.plans[j]) && layout.plans[j].info.progressive;
        });
        layout.needs_restore = layout.needs_restore || seams;
    }
    return layout;
}

std::vector<NormalChannels> surface_normal_channels(std::span<const AttributePlan> plans) {
    std::vector<NormalChannels> normals;
    std::uint32_t at = 0;
    for (const AttributePlan& p : plans) {
        if (!p.info.progressive)
            continue;
        if (p.info.coding == AttributeCoding::octahedral)
            normals.push_back({at + (p.presence ? 1u : 0u), p.info.bits});
        at += p.channels();
    }
    return normals;
}

std::uint32_t surface_channels(std::span<const AttributePlan> plans) {
    std::uint32_t n = 0;
    for (const AttributePlan& p : plans)
        n += p.info.progressive ? p.channels() : 0;
    return n;
}

CodeRows surface_codes(const Mesh& input, std::span<const AttributePlan> plans, const Mesh& surface,
                       std::span<const std::uint32_t> surface_corners,
                       std::span<const std::uint32_t> copy_of) {
    CodeRows rows;
    rows.channels = surface_channels(plans);
    if (rows.channels == 0)
        return rows;
    rows.normals = surface_normal_channels(plans);
    const std::size_t n = input.vertex_count();
    std::vector<std::uint32_t> some_corner(surface.vertex_count(), k_none);
    for (std::uint32_t c = 0; c < surface.face_indices.size(); ++c) {
        std::uint32_t& first = some_corner[surface.face_indices[c]];
        if (first == k_none)
            first = surface_corners.empty() ? c : surface_corners[c];
    }
    const CornerFrame frame = corner_frame(input);
    rows.codes.reserve(surface.vertex_count() * rows.channels);
    for (std::uint32_t s = 0; s < surface.vertex_count(); ++s) {
        for (std::size_t i = 0; i < plans.size(); ++i) {
            const AttributePlan& p = plans[i];
            const MeshAttribute& a = input.attributes[i];
            if (!p.info.progressive)
                continue;
            if (a.scope == AttributeScope::vertex)
                row_codes(p, a.row(s < n ? s : copy_of[s - n]), true, rows.codes);
            else if (some_corner[s] == k_none)
                row_codes(p, {}, false, rows.codes);  // no face: never read
            else
                corner_codes(a, p, input, frame, some_corner[s], rows.codes);
        }
    }
    return rows;
}

std::vector<std::uint8_t> encode_restore_attributes(
    const Mesh& input, std::span<const AttributePlan> plans,
    std::span<const std::uint32_t> output_of_input, std::span<const Vec3d> output_positions,
    std::span<const std::uint32_t> surface_faces, std::span<const std::uint32_t> loose_faces,
    std::span<const std::pair<std::uint32_t, std::uint32_t>> repeated_faces) {
    bool any_surface = false, any_other = false;
    for (const AttributePlan& p : plans) {
        any_surface = any_surface || codes_surface_faces(p);
        any_other = any_other || codes_other_faces(p);
    }
    std::vector<std::uint32_t> order;  // surface faces in cycle order
    if (any_surface || (any_other && !repeated_faces.empty())) {
        Mesh surface;
        std::vector<std::uint32_t> face;
        for (const std::uint32_t f : surface_faces) {
            face.clear();
            for (const std::uint32_t v : input.face(f))
                face.push_back(output_of_input[v]);
            surface.add_face(face);
        }
        order.resize(surface_faces.size());
        for (std::uint32_t s = 0; s < order.size(); ++s)
            order[s] = s;
        sort_by_cycle(surface, order);
    }
    std::vector<ExplicitFace> faces;
    for (const std::uint32_t s : order)
        faces.push_back({surface_faces[s], true});
    const std::size_t surface_count = faces.size();
    for (const std::uint32_t f : loose_faces)
        faces.push_back({f, false});
    if (!repeated_faces.empty()) {
        std::multimap<std::uint32_t, std::uint32_t> by_first;  // repeats ascending per first
        for (const auto& [repeat, first] : repeated_faces)
            by_first.emplace(first, repeat);
        for (const std::uint32_t s : order) {
            const auto [begin, end] = by_first.equal_range(surface_faces[s]);
            for (auto it = begin; it != end; ++it)
                faces.push_back({it->second, true});
        }
    }
    const CornerFrame frame = corner_frame(input);
    ByteWriter part;
    for (std::size_t i = 0; i < plans.size(); ++i) {
        const AttributePlan& p = plans[i];
        if (!codes_surface_faces(p) && !codes_other_faces(p))
            continue;
        const MeshAttribute& a = input.attributes[i];
        CodeRows rows, predictions;
        rows.channels = predictions.channels = p.channels();
        SameVertexReferences same_vertex(output_of_input.size());
        const auto position = [&](std::uint32_t v) -> const Vec3d& { return output_positions[v]; };
        for (std::size_t k = codes_surface_faces(p) ? 0 : surface_count; k < faces.size(); ++k) {
            const std::uint32_t f = faces[k].face;
            const std::span<const std::uint32_t> face = input.face(f);
            const std::uint32_t start = first_corner(face, faces[k].rotate, output_of_input);
            const std::size_t face_rows = a.scope == AttributeScope::face ? 1 : face.size();
            for (std::size_t j = 0; j < face_rows && predicted_by_geometry(p); ++j)
                face_normal_codes(p, face, start, position, predictions.codes);
            if (a.scope == AttributeScope::face) {
                row_codes(p, a.row(f), true, rows.codes);
                continue;
            }
            for (std::uint32_t j = 0; j < face.size(); ++j) {
                const std::uint32_t corner =
                    input.face_offsets[f] + (start + j) % static_cast<std::uint32_t>(face.size());
                corner_codes(a, p, input, frame, corner, rows.codes);
                same_vertex.add(output_of_input[input.face_indices[corner]], j == 0);
            }
        }
        const std::vector<std::uint8_t> bytes =
            predicted_by_geometry(p) ? encode_code_sequence(rows, &predictions)
                                     : encode_code_sequence(rows, nullptr, same_vertex.references);
        part.varint(bytes.size());
        part.bytes(bytes);
    }
    return std::move(part.data());
}

Status attach_surface_attributes(std::span<const AttributePlan> plans, const CodeRows& decoded,
                                 Mesh& mesh) {
    const std::vector<std::uint32_t> offsets = channel_offsets(plans);
    for (std::size_t i = 0; i < plans.size(); ++i) {
        const AttributePlan& p = plans[i];
        if (!p.info.progressive)
            continue;
        AttributeBuilder builder(p);
        switch (p.info.scope) {
            case AttributeScope::vertex:
                for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v)
                    PMC_TRY(builder.add(slice(decoded, v, offsets[i], p)));
                break;
            case AttributeScope::face:
                for (std::size_t f = 0; f < mesh.face_count(); ++f)
                    PMC_TRY(builder.add(slice(decoded, mesh.face(f)[0], offsets[i], p)));
                break;
            case AttributeScope::corner:
                for (const std::uint32_t v : mesh.face_indices)
                    PMC_TRY(builder.add_corner_of(v, slice(decoded, v, offsets[i], p)));
                break;
        }
        mesh.attributes.push_back(builder.take());
    }
    return {};
}

Status attach_restored_attributes(std::span<const std::uint8_t> part,
                                  std::span<const AttributePlan> plans, const CodeRows& decoded,
                                  const RestoredSurface& restored, Mesh& mesh) {
    const std::size_t surface_count = restored.surface_faces;
    bool any_surface = false, any_other = false;
    for (const AttributePlan& p : plans) {
        any_surface = any_surface || codes_surface_faces(p);
        any_other = any_other || codes_other_faces(p);
    }
    const std::size_t repeats = mesh.face_count() - surface_count - restored.loose_faces;
    std::vector<ExplicitFace> faces;
    if (any_surface || (any_other && repeats > 0)) {
        std::vector<std::uint32_t> order(surface_count);
        for (std::uint32_t s = 0; s < order.size(); ++s)
            order[s] = s;
        sort_by_cycle(mesh, order);
        for (const std::uint32_t s : order)
            faces.push_back({s, true});
    }
    for (std::size_t f = surface_count; f < mesh.face_count(); ++f)
        faces.push_back({static_cast<std::uint32_t>(f), f >= surface_count + restored.loose_faces});
    const std::size_t other_start = faces.size() - (mesh.face_count() - surface_count);
    // Where each output vertex's first decoded copy is.
    std::vector<std::uint32_t> first_copy(mesh.vertex_count(), k_none);
    for (std::uint32_t d = 0; d < restored.output_of_decoded.size(); ++d) {
        std::uint32_t& first = first_copy[restored.output_of_decoded[d]];
        if (first == k_none)
            first = d;
    }
    const std::vector<std::uint32_t> offsets = channel_offsets(plans);
    std::vector<std::uint32_t> identity(mesh.vertex_count());
    for (std::uint32_t v = 0; v < identity.size(); ++v)
        identity[v] = v;
    ByteReader reader(part);
    std::vector<MeshAttribute> attributes;
    for (std::size_t i = 0; i < plans.size(); ++i) {
        const AttributePlan& p = plans[i];
        CodeRows explicit_rows, predictions;
        explicit_rows.channels = predictions.channels = p.channels();
        // Explicit rows of face k, by output face (k_none: from the surface).
        std::vector<std::uint32_t> explicit_at(mesh.face_count(), k_none);
        if (codes_surface_faces(p) || codes_other_faces(p)) {
            std::size_t count = 0;
            SameVertexReferences same_vertex(mesh.vertex_count());
            const auto position = [&](std::uint32_t v) -> const Vec3d& {
                return mesh.positions[v];
            };
            for (std::size_t k = codes_surface_faces(p) ? 0 : other_start; k < faces.size(); ++k) {
                const std::uint32_t f = faces[k].face;
                explicit_at[f] = static_cast<std::uint32_t>(count);
                const std::size_t face_rows =
                    p.info.scope == AttributeScope::face ? 1 : mesh.face_degree(f);
                count += face_rows;
                const std::uint32_t start = first_corner(mesh.face(f), faces[k].rotate, identity);
                for (std::size_t j = 0; j < face_rows && predicted_by_geometry(p); ++j)
                    face_normal_codes(p, mesh.face(f), start, position, predictions.codes);
                for (std::size_t j = 0; p.info.scope == AttributeScope::corner && j < face_rows;
                     ++j)
                    same_vertex.add(mesh.face(f)[(start + j) % face_rows], j == 0);
            }
            std::uint64_t length;
            if (!reader.varint(length) || length > reader.remaining())
                return corrupt_part("a sequence runs past the restore LOD");
            const std::span<const std::uint8_t> bytes =
                part.subspan(reader.position(), static_cast<std::size_t>(length));
            (void)reader.skip(static_cast<std::size_t>(length));
            if (predicted_by_geometry(p))
                PMC_TRY(decode_code_sequence(bytes, count, explicit_rows, &predictions));
            else
                PMC_TRY(decode_code_sequence(bytes, count, explicit_rows, nullptr,
                                             same_vertex.references));
        }
        AttributeBuilder builder(p);
        if (p.info.scope == AttributeScope::vertex) {
            for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
                if (first_copy[v] == k_none)
                    return corrupt_part("an output vertex without a decoded copy");
                PMC_TRY(builder.add(slice(decoded, first_copy[v], offsets[i], p)));
            }
        }
        for (std::uint32_t f = 0; f < mesh.face_count() && p.info.scope != AttributeScope::vertex;
             ++f) {
            const std::span<const std::uint32_t> face = mesh.face(f);
            const std::uint32_t at = explicit_at[f];
            if (p.info.scope == AttributeScope::face) {
                PMC_TRY(builder.add(
                    at != k_none ? explicit_rows.row(at)
                                 : slice(decoded, restored.decoded_corners[mesh.face_offsets[f]],
                                         offsets[i], p)));
                continue;
            }
            const bool rotate = f >= surface_count + restored.loose_faces || f < surface_count;
            const std::uint32_t start = first_corner(face, rotate, identity);
            const auto degree = static_cast<std::uint32_t>(face.size());
            for (std::uint32_t j = 0; j < degree; ++j) {
                const std::uint32_t c = mesh.face_offsets[f] + j;
                if (at == k_none) {
                    PMC_TRY(builder.add_corner_of(
                        restored.decoded_corners[c],
                        slice(decoded, restored.decoded_corners[c], offsets[i], p)));
                } else {
                    // Output corner j is the chunk's corner (j - start) of the face.
                    PMC_TRY(builder.add(explicit_rows.row(at + (j + degree - start) % degree)));
                }
            }
        }
        attributes.push_back(builder.take());
    }
    if (reader.remaining() != 0)
        return corrupt_part("bytes after the restore LOD's attribute rows");
    mesh.attributes = std::move(attributes);
    return {};
}

}  // namespace pmc::codec

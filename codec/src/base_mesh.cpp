#include "base_mesh.hpp"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

#include <cstdlib>
#include <optional>
#include <string>

#include "byte_io.hpp"
#include "face_conquest.hpp"
#include "lod_chunk.hpp"
#include "models.hpp"
#include "pmc/codec/validate.hpp"
#include "symbol_io.hpp"

namespace pmc::codec {
namespace {

struct BaseModels {
    BitModel hole;
    UnsignedModel degree, hole_degree, back_reference;
    std::array<BitModel, 3> is_new{};  // context: corner 0, 1, 2+
    std::array<SignedModel, 3> delta;
    BitModel coincident;
    UnsignedModel coincident_back;
    BitModel gates;  // version 9 on: the faces leave their gate's corners implied
    BitModel mean;   // version 11 on: positions predicted by the neighbours' mean
};

// Whether two edges join the same two vertices.
bool has_parallel_edges(const HalfedgeMesh& mesh) {
    std::unordered_set<std::uint64_t> seen;
    for (Index h = 0; h < mesh.halfedge_slots(); ++h) {
        if (!mesh.edge_alive(h))
            continue;
        if (!seen.insert(std::uint64_t{mesh.from(h)} << 32 | mesh.to(h)).second)
            return true;
    }
    return false;
}

std::uint64_t position_key(const IVec3& p) {
    std::uint64_t h = 1469598103934665603ull;
    for (const std::int32_t c : p)
        h = (h ^ static_cast<std::uint32_t>(c)) * 1099511628211ull;
    return h;
}

Error corrupt(const std::string& what) {
    return make_error(ErrorCode::corrupt_stream, "corrupt base mesh: " + what);
}

// The decoder's copy of the conquest's gate queue (face_conquest.hpp) over the faces read so
// far, as directed edges: a gate (u, v) leads into the face that will run u -> v.
class GateQueue {
  public:
    // The next gate no face read runs along yet, if any is left.
    std::optional<std::pair<Index, Index>> next() {
        while (m_head < m_queue.size()) {
            const std::pair<Index, Index> gate = m_queue[m_head++];
            if (!m_used.contains(key(gate.first, gate.second)))
                return gate;
        }
        m_queue.clear();
        m_head = 0;
        return std::nullopt;
    }
    // Records a face read (its corners from its gate on) and queues its gates, as the
    // conquest does: the reverse of each edge after the gate that no face read runs along.
    // False when the face runs along an edge that a face read (itself included) runs along.
    bool add_face(std::span<const std::uint32_t> corners) {
        const std::size_t d = corners.size();
        for (std::size_t i = 0; i < d; ++i) {
            if (!m_used.insert(key(corners[i], corners[(i + 1) % d])).second)
                return false;
        }
        for (std::size_t i = 1; i < d; ++i) {
            const Index u = corners[(i + 1) % d], v = corners[i];
            if (!m_used.contains(key(u, v)))
                m_queue.emplace_back(u, v);
        }
        return true;
    }

  private:
    static std::uint64_t key(Index u, Index v) { return std::uint64_t{u} << 32 | v; }
    std::unordered_set<std::uint64_t> m_used;
    std::vector<std::pair<Index, Index>> m_queue;
    std::size_t m_head = 0;
};

// Each base vertex's earlier neighbours: the corners that follow it in the faces (hole faces
// included) and have a smaller number. Work: O(corners).
struct EarlierNeighbours {
    std::vector<std::uint32_t> offsets;  // vertex i's are ids[offsets[i] .. offsets[i + 1])
    std::vector<std::uint32_t> ids;
};

EarlierNeighbours earlier_neighbours(std::span<const std::uint32_t> face_offsets,
                                     std::span<const std::uint32_t> corners,
                                     std::size_t vertex_count) {
    EarlierNeighbours n;
    n.offsets.assign(vertex_count + 1, 0);
    auto each = [&](auto&& visit) {
        for (std::size_t f = 0; f + 1 < face_offsets.size(); ++f) {
            const std::uint32_t begin = face_offsets[f], end = face_offsets[f + 1];
            for (std::uint32_t c = begin; c < end; ++c) {
                const std::uint32_t v = corners[c];
                const std::uint32_t next = corners[c + 1 < end ? c + 1 : begin];
                if (next < v)
                    visit(v, next);
            }
        }
    };
    each([&](std::uint32_t v, std::uint32_t) { ++n.offsets[v + 1]; });
    for (std::size_t i = 0; i < vertex_count; ++i)
        n.offsets[i + 1] += n.offsets[i];
    n.ids.resize(n.offsets[vertex_count]);
    std::vector<std::uint32_t> fill(n.offsets.begin(), n.offsets.end() - 1);
    each([&](std::uint32_t v, std::uint32_t u) { n.ids[fill[v]++] = u; });
    return n;
}

// Vertex i's prediction (base_mesh.hpp): the rounded mean of its earlier neighbours'
// `positions`, or `fallback` when it has none.
IVec3 neighbour_mean(const EarlierNeighbours& n, std::size_t i, std::span<const IVec3> positions,
                     const IVec3& fallback) {
    const std::uint32_t begin = n.offsets[i], end = n.offsets[i + 1];
    if (begin == end)
        return fallback;
    std::int64_t sum[3] = {0, 0, 0};
    for (std::uint32_t j = begin; j < end; ++j) {
        for (int k = 0; k < 3; ++k)
            sum[k] += positions[n.ids[j]][k];
    }
    IVec3 mean;
    for (int k = 0; k < 3; ++k)
        mean[k] = static_cast<std::int32_t>(div_round(sum[k], end - begin));
    return mean;
}

}  // namespace

namespace {

// The base chunk with the gates bit (version 9 on) when `gates_bit`, faces leaving their gate's
// corners implied when `implied`; nullopt when the decoder's queue would not follow the
// conquest (it cannot when two edges join the same vertices: they look alike to it).
std::optional<EncodedBaseMesh> encode_with(const HalfedgeMesh& mesh,
                                           std::span<const Index> departures,
                                           std::span<const Index> isolated,
                                           Coincidences coincidences, bool gates_bit,
                                           bool implied_corners, std::span<const Index> copy_key,
                                           BasePositions prediction, bool prediction_bit) {
    EncodedBaseMesh out;
    std::vector<Index> base_id(mesh.vertex_slots(), k_none);
    StampSet conquered;
    LargeVector<Index> queue;
    SymbolWriter w;
    BaseModels models;
    std::uint64_t face_count = 0;
    std::vector<Index> predictor;  // per base vertex: the vertex its position is coded against
    BaseCoding coding = BaseCoding::listed;
    if (gates_bit) {
        int gates = implied_corners ? 1 : 0;
        w.bit(models.gates, gates);
        coding = implied_corners ? BaseCoding::gates : BaseCoding::listed;
    }
    if (prediction_bit) {
        int mean = prediction == BasePositions::neighbour_mean ? 1 : 0;
        w.bit(models.mean, mean);
    }
    bool follows = true;
    // The decoder's queue, run here too: a face it has a gate for leaves that gate's corners
    // implied (without parallel edges, its gates are the conquest's).
    GateQueue gates;
    std::vector<std::uint32_t> corners;
    std::vector<std::uint32_t> face_offsets{0}, all_corners;  // every face's, in base ids
    face_conquest(mesh, departures, conquered, queue, [&](Index f, Index gate) {
        ++face_count;
        int hole = mesh.is_hole(f) ? 1 : 0;
        w.bit(models.hole, hole);
        std::uint32_t degree_minus_3 = mesh.face_degree(f) - 3;
        w.uint(hole ? models.hole_degree : models.degree, degree_minus_3);
        int corner = 0;
        Index previous_corner = k_none;  // base id of the face's previous corner
        Index h = gate;
        corners.clear();
        if (coding == BaseCoding::gates) {
            if (const std::optional<std::pair<Index, Index>> implied = gates.next()) {
                if (implied->first != base_id[mesh.from(gate)] ||
                    implied->second != base_id[mesh.to(gate)])
                    follows = false;
                corners = {implied->first, implied->second};
                previous_corner = implied->second;
                corner = 2;
                h = mesh.next(mesh.next(gate));
            }
        }
        do {
            const Index v = mesh.from(h);
            int is_new = base_id[v] == k_none ? 1 : 0;
            w.bit(models.is_new[std::min(corner, 2)], is_new);
            if (is_new) {
                const Index id = static_cast<Index>(out.vertex_order.size());
                base_id[v] = id;
                out.vertex_order.push_back(v);
                predictor.push_back(previous_corner != k_none ? previous_corner
                                    : id > 0                  ? id - 1
                                                              : k_none);
            } else {
                std::uint32_t back =
                    static_cast<std::uint32_t>(out.vertex_order.size()) - 1 - base_id[v];
                w.uint(models.back_reference, back);
            }
            previous_corner = base_id[v];
            corners.push_back(base_id[v]);
            ++corner;
            h = mesh.next(h);
        } while (h != gate);
        if (coding == BaseCoding::gates && !gates.add_face(corners))
            follows = false;
        all_corners.insert(all_corners.end(), corners.begin(), corners.end());
        face_offsets.push_back(static_cast<std::uint32_t>(all_corners.size()));
    });
    if (!follows)
        return std::nullopt;
    for (const Index v : isolated) {
        const Index id = static_cast<Index>(out.vertex_order.size());
        out.vertex_order.push_back(v);
        predictor.push_back(id > 0 ? id - 1 : k_none);
    }
    // The last vertex at each position (hashed; a hash collision is checked against the
    // position itself, so it only costs a residual).
    // With copy keys, the last vertex of each key instead; a vertex without a key is never
    // coincident then.
    std::unordered_map<std::uint64_t, Index> last_at;
    std::vector<IVec3> positions(out.vertex_order.size());
    for (std::size_t i = 0; i < positions.size(); ++i)
        positions[i] = mesh.position(out.vertex_order[i]);
    EarlierNeighbours neighbours;
    if (prediction == BasePositions::neighbour_mean)
        neighbours = earlier_neighbours(face_offsets, all_corners, positions.size());
    for (std::size_t i = 0; i < out.vertex_order.size(); ++i) {
        const Index v = out.vertex_order[i];
        const IVec3& p = mesh.position(v);
        if (coincidences == Coincidences::coded && !copy_key.empty() && copy_key[v] == k_none) {
            int same = 0;
            w.bit(models.coincident, same);
        } else if (coincidences == Coincidences::coded) {
            const std::uint64_t key = copy_key.empty() ? position_key(p) : copy_key[v];
            const auto [it, added] = last_at.try_emplace(key, static_cast<Index>(i));
            int same = !added && mesh.position(out.vertex_order[it->second]) == p ? 1 : 0;
            w.bit(models.coincident, same);
            if (same) {
                std::uint32_t back = static_cast<std::uint32_t>(i) - 1 - it->second;
                w.uint(models.coincident_back, back);
            }
            it->second = static_cast<Index>(i);
            if (same)
                continue;
        }
        const IVec3 fallback = predictor[i] == k_none ? IVec3{0, 0, 0} : positions[predictor[i]];
        const IVec3 q = prediction == BasePositions::neighbour_mean
                            ? neighbour_mean(neighbours, i, positions, fallback)
                            : fallback;
        for (int k = 0; k < 3; ++k) {
            std::int32_t d = p[k] - q[k];
            w.sint(models.delta[k], d);
        }
    }
    ByteWriter head;
    head.varint(out.vertex_order.size());
    head.varint(face_count);
    head.bytes(w.encoder().finish());
    out.bytes = std::move(head.data());
    return out;
}

}  // namespace

EncodedBaseMesh encode_base_mesh(const HalfedgeMesh& mesh, std::span<const Index> departures,
                                 std::span<const Index> isolated, Coincidences coincidences,
                                 BaseCoding coding, std::span<const Index> copy_key,
                                 std::optional<BasePositions> prediction) {
    if (coding == BaseCoding::listed) {
        return *encode_with(mesh, departures, isolated, coincidences, false, false, copy_key,
                            BasePositions::previous_corner, false);
    }
    // The decoder's gate queue knows edges by their vertices, so two edges between the same
    // vertices (the surface cut can leave them) would confuse it: such a mesh lists every
    // corner, and the first bit says which way the faces are coded. The second says which
    // prediction the positions take: the cheaper (a fine mesh, as a LOD 0 that barely
    // decimates is, codes better from the previous corner, a coarse one from the mean).
    // Whether the gates imply corners depends on the faces alone, so the first rule's attempt
    // settles it for the second.
    bool implied = !has_parallel_edges(mesh);
    std::optional<EncodedBaseMesh> best;
    for (const BasePositions rule :
         {BasePositions::neighbour_mean, BasePositions::previous_corner}) {
        if (prediction && rule != *prediction)
            continue;
        std::optional<EncodedBaseMesh> out;
        if (implied)
            out = encode_with(mesh, departures, isolated, coincidences, true, true, copy_key, rule,
                              true);
        if (!out) {
            implied = false;
            out = encode_with(mesh, departures, isolated, coincidences, true, false, copy_key, rule,
                              true);
        }
        if (!best || out->bytes.size() < best->bytes.size())
            best = std::move(out);
    }
    return std::move(*best);
}

Result<DecodedBaseMesh> decode_base_mesh(std::span<const std::uint8_t> chunk,
                                         std::uint64_t expected_vertices,
                                         std::uint64_t expected_faces, Coincidences coincidences,
                                         BaseCoding coding, bool prediction_bit) {
    ByteReader head(chunk);
    std::uint64_t vertex_count, face_count;
    if (!head.varint(vertex_count) || !head.varint(face_count))
        return corrupt("missing counts");
    if (vertex_count != expected_vertices)
        return corrupt("vertex count disagrees with LOD 0");
    // Holes are at most one per boundary vertex, so this bounds every allocation below.
    if (face_count > expected_faces + vertex_count)
        return corrupt("too many faces");
    SymbolReader r(chunk.subspan(head.position()));
    BaseModels models;
    if (coding == BaseCoding::gates) {
        int gates = 0;
        if (!r.bit(models.gates, gates))
            return corrupt("missing coding bit");
        coding = gates ? BaseCoding::gates : BaseCoding::listed;
    }
    BasePositions prediction = BasePositions::previous_corner;
    if (prediction_bit) {
        int mean = 0;
        if (!r.bit(models.mean, mean))
            return corrupt("missing prediction bit");
        prediction = mean ? BasePositions::neighbour_mean : BasePositions::previous_corner;
    }
    std::vector<std::uint32_t> offsets{0}, indices;
    std::vector<std::uint8_t> holes;
    std::vector<Index> departure_faces;
    std::vector<Index> predictor;
    holes.reserve(face_count);
    offsets.reserve(face_count + 1);
    std::uint64_t next_vertex = 0, real_faces = 0;
    GateQueue gates;
    for (std::uint64_t f = 0; f < face_count; ++f) {
        int hole;
        std::uint32_t degree;
        if (!r.bit(models.hole, hole) ||
            !r.uint(hole ? models.hole_degree : models.degree, degree)) {
            return corrupt("truncated face " + std::to_string(f));
        }
        degree += 3;
        if (degree > vertex_count || degree < 3)
            return corrupt("face degree out of range");
        if (indices.size() + degree > (1ull << 31))
            return corrupt("too many corners");
        std::uint64_t previous_corner = UINT64_MAX;
        const std::size_t first_corner = indices.size();
        std::uint32_t c = 0;
        if (coding == BaseCoding::gates) {
            if (const std::optional<std::pair<Index, Index>> gate = gates.next()) {
                indices.push_back(gate->first);
                indices.push_back(gate->second);
                previous_corner = gate->second;
                c = 2;
            }
        }
        for (; c < degree; ++c) {
            int is_new;
            if (!r.bit(models.is_new[std::min<std::uint32_t>(c, 2)], is_new)) {
                return corrupt("truncated face " + std::to_string(f));
            }
            if (coding == BaseCoding::gates && c == 0 && !is_new)
                return corrupt("face " + std::to_string(f) +
                               " starts a component at a known vertex");
            std::uint64_t v;
            if (is_new) {
                if (next_vertex >= vertex_count)
                    return corrupt("more vertices than announced");
                if (c == 0)
                    departure_faces.push_back(static_cast<Index>(f));
                predictor.push_back(previous_corner != UINT64_MAX
                                        ? static_cast<Index>(previous_corner)
                                    : next_vertex > 0 ? static_cast<Index>(next_vertex - 1)
                                                      : k_none);
                v = next_vertex++;
            } else {
                std::uint32_t back;
                if (!r.uint(models.back_reference, back))
                    return corrupt("truncated reference");
                if (back >= next_vertex)
                    return corrupt("vertex reference out of range");
                v = next_vertex - 1 - back;
            }
            indices.push_back(static_cast<std::uint32_t>(v));
            previous_corner = v;
        }
        offsets.push_back(static_cast<std::uint32_t>(indices.size()));
        if (coding == BaseCoding::gates &&
            !gates.add_face(std::span(indices).subspan(first_corner)))
            return corrupt("face " + std::to_string(f) + " runs along an edge twice");
        holes.push_back(static_cast<std::uint8_t>(hole));
        if (!hole)
            ++real_faces;
    }
    if (real_faces != expected_faces)
        return corrupt("face count disagrees with LOD 0");
    for (std::uint64_t id = next_vertex; id < vertex_count; ++id) {
        predictor.push_back(id > 0 ? static_cast<Index>(id - 1) : k_none);
    }
    std::vector<IVec3> positions(vertex_count);
    EarlierNeighbours neighbours;
    if (prediction == BasePositions::neighbour_mean)
        neighbours = earlier_neighbours(offsets, indices, positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        if (coincidences == Coincidences::coded) {
            int same;
            if (!r.bit(models.coincident, same))
                return corrupt("truncated positions");
            if (same) {
                std::uint32_t back;
                if (!r.uint(models.coincident_back, back) || back >= i)
                    return corrupt("coincident vertex reference out of range");
                positions[i] = positions[i - 1 - back];
                continue;
            }
        }
        // Predictors and earlier neighbours precede the vertex, so they are decoded already.
        const IVec3 fallback = predictor[i] == k_none ? IVec3{0, 0, 0} : positions[predictor[i]];
        const IVec3 q = prediction == BasePositions::neighbour_mean
                            ? neighbour_mean(neighbours, i, positions, fallback)
                            : fallback;
        for (int k = 0; k < 3; ++k) {
            std::int32_t d;
            if (!r.sint(models.delta[k], d))
                return corrupt("truncated positions");
            const std::int64_t c = static_cast<std::int64_t>(q[k]) + d;
            if (std::abs(c) > k_max_coordinate)
                return corrupt("position out of range");
            positions[i][k] = static_cast<std::int32_t>(c);
        }
    }
    // The base mesh, holes included, must be a closed 2-manifold.
    Mesh check;
    check.positions.resize(vertex_count, Vec3d{0, 0, 0});
    check.face_offsets = offsets;
    check.face_indices = indices;
    ManifoldReport report;
    if (Status s = validate_mesh(check, "", &report); !s.ok())
        return corrupt(s.error().message);
    if (report.boundary_edges != 0)
        return corrupt("open edges outside hole faces");
    PMC_TRY_ASSIGN(HalfedgeMesh mesh,
                   HalfedgeMesh::build(std::move(positions), offsets, indices, holes));
    DecodedBaseMesh out{std::move(mesh), {}};
    for (const Index f : departure_faces) {
        if (out.mesh.is_hole(f))
            return corrupt("a component starts with a hole face");
        out.departures.push_back(out.mesh.face_halfedge(f));
    }
    return out;
}

}  // namespace pmc::codec

#include "lod_chunk.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <type_traits>

#include "face_conquest.hpp"
#include "frenet.hpp"
#include "geometry.hpp"
#include "models.hpp"
#include "symbol_io.hpp"

namespace pmc::codec {
namespace {

int degree_context(std::uint32_t degree) {
    return static_cast<int>(std::min<std::uint32_t>(degree, 8) - 3);
}

// The dot product of p - apex and q - apex, and their squared lengths.
struct Corner {
    double dot = 0, pp = 0, qq = 0;
};
Corner corner(const DVec3& apex, const DVec3& p, const DVec3& q) {
    Corner c;
    for (int k = 0; k < 3; ++k) {
        const double dp = p[k] - apex[k], dq = q[k] - apex[k];
        c.dot += dp * dq;
        c.pp += dp * dp;
        c.qq += dq * dq;
    }
    return c;
}

// An edge symbol's context, for the edge between a patch face and face `other`: the degree of
// `other` when it is not a patch (3 .. 9+), or "both faces are patches"; times the edge's group
// (PatchEdge::group): the patch face's degree before format 12, the angle at the centre from
// 12, which tells an edge re-edging inserted from a triangle's far better.
int edge_context(std::span<const std::uint32_t> face_degree, Index other, bool other_is_patch,
                 int group) {
    int other_context = k_edge_contexts - 1;
    if (!other_is_patch)
        other_context = static_cast<int>(std::min<std::uint32_t>(face_degree[other], 9)) - 3;
    return group * k_edge_contexts + other_context;
}

// The edge group before format 12: the patch face's degree, 3-4, 5-6 or 7+.
int patch_degree_group(std::uint32_t degree) {
    return degree <= 4 ? 0 : degree <= 6 ? 1 : 2;
}

// Connectivity prediction from geometry (Section 4.1): running means of a measure (face area,
// edge length) over the two classes seen so far in this conquest; the predicted class is the
// one whose mean is closer. The prediction is used as a context of the symbol's model rather
// than coded as "prediction verified": that keeps the other contexts and learns how reliable
// the prediction is. Only +, -, *, /, sqrt in double, in conquest order: deterministic.
class ClassMeans {
  public:
    static constexpr int k_unknown = 2;

    int predict(double x) const {
        if (m_count[0] == 0 || m_count[1] == 0)
            return k_unknown;
        const double m0 = m_sum[0] / m_count[0], m1 = m_sum[1] / m_count[1];
        const double d0 = x > m0 ? x - m0 : m0 - x, d1 = x > m1 ? x - m1 : m1 - x;
        return d0 <= d1 ? 0 : 1;
    }
    // The two means differ by less than 10% (the paper's threshold): area says little.
    bool ambiguous() const {
        if (m_count[0] == 0 || m_count[1] == 0)
            return true;
        const double m0 = m_sum[0] / m_count[0], m1 = m_sum[1] / m_count[1];
        const double hi = m0 > m1 ? m0 : m1, diff = m0 > m1 ? m0 - m1 : m1 - m0;
        return diff < 0.1 * hi;
    }
    void add(int cls, double x) {
        m_sum[cls] += x;
        ++m_count[cls];
    }

  private:
    double m_sum[2] = {0, 0};
    double m_count[2] = {0, 0};
};

double edge_length(const HalfedgeMesh& mesh, Index h) {
    const IVec3& a = mesh.position(mesh.from(h));
    const IVec3& b = mesh.position(mesh.to(h));
    double s = 0;
    for (int k = 0; k < 3; ++k) {
        const double d = static_cast<double>(b[k]) - static_cast<double>(a[k]);
        s += d * d;
    }
    return std::sqrt(s);
}

constexpr std::size_t k_edge_prefetch_distance = 16;

Error corrupt(const char* what) {
    return make_error(ErrorCode::corrupt_stream, std::string("corrupt LOD chunk: ") + what);
}

// Section 4.2's prediction from the average Laplacian l of the patch's vertices, with the sign
// that fits the Laplacian as the paper defines it (mean of neighbours minus the vertex): on a
// convex region l points inwards while the removed vertex sits outside its patch, so the
// residual is predicted as -alpha * l (alpha = 1/2). With the opposite sign the prediction
// made the corpus 1.2 bpv larger at 12 bits; with this one it is 1.1 bpv smaller than none.
IVec3 curvature_prediction(const HalfedgeMesh& mesh, Index gate, bool enabled,
                           LaplacianCache& cache) {
    if (!enabled)
        return {0, 0, 0};
    const DVec3 l = average_laplacian(mesh, gate, cache);
    return {static_cast<std::int32_t>(round_to_int(-0.5 * l[0])),
            static_cast<std::int32_t>(round_to_int(-0.5 * l[1])),
            static_cast<std::int32_t>(round_to_int(-0.5 * l[2]))};
}

template <typename Io>
bool code_local(Io& io, LodModels& models, IVec3& local) {
    return io.sint(models.tangential, local[0]) && io.sint(models.tangential, local[1]) &&
           io.sint(models.normal, local[2]);
}

// The residual in the patch's frame, minus the curvature prediction.
// A boundary centre's residual has no curvature prediction: the Laplacians of a ring cut open
// by its hole do not point where the boundary bends.
template <typename Io>
bool code_residual(Io& io, LodModels& models, const HalfedgeMesh& mesh, Index gate,
                   const DVec3& normal, const LodCodingOptions& options, bool boundary,
                   LaplacianCache& laplacians, IVec3& residual) {
    const IVec3 pred =
        curvature_prediction(mesh, gate, options.curvature_prediction && !boundary, laplacians);
    const IntegerRotation rot = patch_rotation(mesh, gate, normal);
    IVec3 local{};
    if constexpr (!Io::k_decoding) {
        local = rotate_to_local(
            rot, {residual[0] - pred[0], residual[1] - pred[1], residual[2] - pred[2]});
    }
    if (!code_local(io, models, local))
        return false;
    if constexpr (Io::k_decoding) {
        for (std::int32_t c : local) {
            if (std::abs(static_cast<std::int64_t>(c)) > k_max_coordinate)
                return false;
        }
        const IVec3 world = rotate_to_world(rot, local);
        for (int k = 0; k < 3; ++k) {
            const std::int64_t r = static_cast<std::int64_t>(world[k]) + pred[k];
            if (std::abs(r) > k_max_coordinate)
                return false;
            residual[k] = static_cast<std::int32_t>(r);
        }
    }
    return true;
}

// One connectivity symbol: in `predicted_model`, or when logging in both lanes (lane 0 in the
// model of the same context without prediction).
template <typename Io>
bool code_symbol(Io& io, BitModel& predicted_model, BitModel& plain_model, int& value) {
    if constexpr (std::is_same_v<Io, LogWriter>) {
        return io.lane_bit(plain_model, predicted_model, value);
    } else {
        (void)plain_model;
        return io.bit(predicted_model, value);
    }
}

// The symbol of patch edge e: inserted by re-edging or not.
template <typename Io>
bool code_edge(Io& io, const LodScratch::PatchEdge& e, const LodTruth* truth, int predict,
               LodModels& models, ClassMeans& edge_means, LodContent& content,
               const LodScratch& scratch) {
    const int context =
        edge_context(scratch.face_degree, e.across, scratch.face_patch.contains(e.across), e.group);
    int predicted = ClassMeans::k_unknown;
    if (predict)
        predicted = edge_means.predict(e.length);
    int inserted = 0;
    if constexpr (!Io::k_decoding)
        inserted = truth->edge_inserted[e.halfedge >> 1] == truth->stamp;
    const int base = (e.ends * k_edge_groups * k_edge_contexts + context) * k_prediction_contexts;
    if (!code_symbol(io, models.edge[base + predicted], models.edge[base + ClassMeans::k_unknown],
                     inserted)) {
        return false;
    }
    if (predict)
        edge_means.add(inserted, e.length);
    if (inserted)
        content.inserted_edges.push_back(e.halfedge);
    return true;
}

// Records the edges of patch face f that carry a symbol and no earlier patch face recorded,
// from its gate (see LodScratch::PatchEdge). When there is a `centre`, where the face's centre
// goes (format 12), the edges' group is the angle they subtend there, and their ends context
// that of the face across's corners at them; otherwise `degree_group` and 0.
void record_patch_edges(const HalfedgeMesh& mesh, Index f, Index gate, int predict,
                        const std::optional<DVec3>& centre, int degree_group, LodScratch& scratch) {
    Index h = gate;
    do {
        if (!scratch.edge_done.contains(h >> 1)) {
            scratch.edge_done.insert(h >> 1);
            const Index across = mesh.face(mesh.twin(h));
            if (!mesh.is_hole(across)) {  // holes never change: no symbol
                int group = degree_group, ends = 0;
                if (centre) {
                    const IVec3& a = mesh.position(mesh.from(h));
                    const IVec3& b = mesh.position(mesh.to(h));
                    const Index t = mesh.twin(h);  // b -> a, in the face across
                    group = edge_angle_context(a, b, *centre);
                    ends = edge_ends_context(a, b, mesh.position(mesh.to(mesh.next(t))),
                                             mesh.position(mesh.from(mesh.prev(t))));
                }
                scratch.patch_edges.push_back(
                    {h, f, across, predict ? edge_length(mesh, h) : 0.0, group, ends});
            }
        }
        h = mesh.next(h);
    } while (h != gate);
}

}  // namespace

int edge_angle_context(const IVec3& a, const IVec3& b, const DVec3& centre) {
    // cos(22.5 k degrees) for k = 1 .. 7: the context is the number of bounds above the cosine,
    // dot / sqrt(|a - c|^2 |b - c|^2), compared without the division.
    static constexpr double k_cosine_bounds[k_edge_angle_contexts - 1] = {
        0.92387953251128674,  0.70710678118654757,  0.38268343236508984, 0.0,
        -0.38268343236508984, -0.70710678118654757, -0.92387953251128674};
    const Corner c = corner(centre, to_double(a), to_double(b));
    if (c.pp == 0 || c.qq == 0)
        return 0;
    const double lengths = std::sqrt(c.pp * c.qq);
    int context = 0;
    while (context < k_edge_angle_contexts - 1 && c.dot < k_cosine_bounds[context] * lengths)
        ++context;
    return context;
}

int edge_ends_context(const IVec3& a, const IVec3& b, const IVec3& after_a, const IVec3& before_b) {
    const DVec3 da = to_double(a), db = to_double(b);
    const Corner at_a = corner(da, db, to_double(after_a));
    const Corner at_b = corner(db, da, to_double(before_b));
    if (at_a.pp == 0 || at_a.qq == 0 || at_b.qq == 0)
        return 0;
    // With the edge's length l and the other sides' m, n: l m cos and l m sin of each angle
    // (the sine by Lagrange's identity, as both angles lie in [0, pi]); then the sum s of the
    // angles by the addition formulas, scaled by l^2 m n.
    const double sin_a = std::sqrt(std::max(0.0, at_a.pp * at_a.qq - at_a.dot * at_a.dot));
    const double sin_b = std::sqrt(std::max(0.0, at_b.pp * at_b.qq - at_b.dot * at_b.dot));
    const double cos_sum = at_a.dot * at_b.dot - sin_a * sin_b;
    const double sin_sum = sin_a * at_b.dot + at_a.dot * sin_b;
    const double half = 0.5 * at_a.pp * std::sqrt(at_a.qq * at_b.qq);
    if (sin_sum >= 0)  // s in [0, pi]
        return cos_sum > half ? 0 : cos_sum > -half ? 1 : 2;
    return cos_sum < -half ? 3 : cos_sum < half ? 4 : 5;
}

const BoundaryTwins::Entry* BoundaryTwins::find_or_add(const IVec3& a, const IVec3& b) {
    const bool a_first = a < b;
    const IVec3& low = a_first ? a : b;
    const IVec3& high = a_first ? b : a;
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (const std::int32_t c : {low[0], low[1], low[2], high[0], high[1], high[2]})
        h = (h ^ static_cast<std::uint32_t>(c)) * 0x100000001b3ull;
    m_last = k_none;
    const auto [it, added] = m_slots.try_emplace(h, static_cast<Index>(m_entries.size()));
    if (!added) {
        const Entry& e = m_entries[it->second];
        // A hash shared by another edge: not a twin (both sides see the same collision).
        return e.low == low && e.high == high ? &e : nullptr;
    }
    m_entries.push_back({low, high, {0, 0, 0}});
    m_last = it->second;
    return nullptr;
}

template <typename Io>
Status code_lod_chunk(Io& io, const HalfedgeMesh& mesh, std::span<const Index> departures,
                      const LodTruth* truth, const LodCodingOptions& options,
                      std::uint64_t max_patches, LodModels& models, LodContent& content,
                      LodScratch& scratch) {
    content.patches.clear();
    content.patch_truth_index.clear();
    content.inserted_edges.clear();
    content.face_order.clear();
    content.all_convex = true;
    scratch.patch_edges.clear();
    scratch.edge_done.reset(mesh.halfedge_slots() / 2);
    scratch.face_patch.reset(mesh.face_slots());
    mesh.start_numbering(scratch.numbering);
    if (options.curvature_prediction)
        scratch.laplacians.reset(mesh.vertex_slots());
    scratch.twins.clear();
    if (scratch.face_degree.size() < mesh.face_slots())
        scratch.face_degree.resize(mesh.face_slots());
    bool failed = false;
    const char* failure = "";
    // The encoder logs both lanes, so it works out the predictions whenever they are allowed.
    int predict = options.prediction_allowed ? 1 : 0;
    if constexpr (Io::k_decoding) {
        if (options.prediction_allowed && !io.raw_bit(predict))
            return corrupt("empty chunk");
    }
    ClassMeans face_means, edge_means;

    face_conquest(
        mesh, departures, scratch.conquered, scratch.queue,
        [&](Index f, Index gate, std::uint32_t degree) {
            content.face_order.push_back(f);
            mesh.number_face(gate, scratch.numbering);
            // The face's Newell normal from the gate, computed at most once: the convexity
            // test, the area prediction and the patch frame all need it.
            DVec3 normal{};
            bool have_normal = false;
            auto face_normal = [&]() -> const DVec3& {
                if (!have_normal) {
                    normal = newell_normal(mesh, gate);
                    have_normal = true;
                }
                return normal;
            };
            if constexpr (!Io::k_decoding) {
                if (content.all_convex && degree > 3 && !mesh.is_hole(f) &&
                    !is_convex_face(mesh, gate, face_normal()))
                    content.all_convex = false;
            }
            if (failed || mesh.is_hole(f))
                return;
            const Index across = mesh.face(mesh.twin(gate));
            const int across_state = (!scratch.conquered.contains(across) || mesh.is_hole(across))
                                         ? 2
                                     : scratch.face_patch.contains(across) ? 1
                                                                           : 0;
            scratch.face_degree[f] = degree;
            int predicted = ClassMeans::k_unknown;
            double area = 0;
            if (predict) {
                area = face_area(face_normal());
                predicted = face_means.predict(area);
                if (face_means.ambiguous()) {
                    // Regular meshes can give both classes the same mean area: predict the opposite
                    // of the type most of the conquered neighbours have.
                    int count[2] = {0, 0};
                    Index h = gate;
                    do {
                        const Index t = mesh.face(mesh.twin(h));
                        if (scratch.conquered.contains(t) && !mesh.is_hole(t))
                            ++count[scratch.face_patch.contains(t) ? 1 : 0];
                        h = mesh.next(h);
                    } while (h != gate);
                    predicted = count[1] > count[0]   ? 0
                                : count[0] > count[1] ? 1
                                                      : ClassMeans::k_unknown;
                }
            }
            const int context = degree_context(degree) * k_across_contexts + across_state;
            int is_patch = 0;
            if constexpr (!Io::k_decoding)
                is_patch = truth->face_patch[f].step == truth->stamp;
            if (!code_symbol(io, models.face[context * k_prediction_contexts + predicted],
                             models.face[context * k_prediction_contexts + ClassMeans::k_unknown],
                             is_patch)) {
                failed = true;
                failure = "face symbols run past the chunk";
                return;
            }
            if (predict)
                face_means.add(is_patch, area);
            if (!is_patch)
                return;
            if (content.patches.size() >= max_patches) {
                failed = true;
                failure = "more patch faces than the LOD table allows";
                return;
            }
            scratch.face_patch.insert(f);
            IVec3 residual{};
            if constexpr (!Io::k_decoding) {
                const PatchMark& mark = truth->face_patch[f];
                residual = mark.residual;
                content.patch_truth_index.push_back(mark.index);
            }
            Index hole_edge = k_none;
            if (options.boundary_centres) {
                // The face's hole edges, from its gate. A face with exactly one says whether its
                // centre was on it; from format 11 (several_hole_edges) a face with any says
                // whether its centre was on one, and one with several then which ("is it this
                // one?" for each but the last).
                scratch.hole_edges.clear();
                Index h = gate;
                do {
                    if (mesh.is_hole(mesh.face(mesh.twin(h))))
                        scratch.hole_edges.push_back(h);
                    h = mesh.next(h);
                } while (h != gate);
                const std::size_t count = scratch.hole_edges.size();
                const bool asked = options.several_hole_edges ? count > 0 : count == 1;
                int boundary = 0;
                std::size_t which = 0;
                if constexpr (!Io::k_decoding) {
                    const PatchMark& mark = truth->face_patch[f];
                    boundary = mark.boundary ? 1 : 0;
                    while (boundary && (scratch.hole_edges[which] >> 1) != mark.hole_edge)
                        ++which;
                }
                const int boundary_context = count > 1 ? 2 : degree == 3 ? 0 : 1;
                bool ok = !asked || io.bit(models.boundary[boundary_context], boundary);
                std::size_t chosen = boundary ? count - 1 : 0;
                for (std::size_t i = 0; ok && boundary && i + 1 < count; ++i) {
                    int here = which == i ? 1 : 0;
                    ok = io.bit(models.boundary_which[0], here);
                    if (here) {
                        chosen = i;
                        break;
                    }
                }
                if (!ok) {
                    failed = true;
                    failure = "face symbols run past the chunk";
                    return;
                }
                if (boundary)
                    hole_edge = scratch.hole_edges[chosen];
            }
            // A chord vertex's face (decimation.hpp) says so; an ear's two corners are its hole
            // edge's ends, another's are said corner by corner from the gate (none once the
            // corners left are the ends still to find).
            int chord = 0;
            Index chord_a = k_none, chord_b = k_none;
            if (options.chords) {
                if constexpr (!Io::k_decoding)
                    chord = truth->face_patch[f].chord ? 1 : 0;
                bool ok = io.bit(models.chord[hole_edge != k_none ? 1 : 0], chord);
                if (ok && chord && hole_edge != k_none) {
                    chord_a = hole_edge;
                    chord_b = mesh.prev(hole_edge);
                } else if (ok && chord) {
                    int found = 0;
                    Index h = gate;
                    for (std::uint32_t i = 0; ok && found < 2 && i < degree;
                         ++i, h = mesh.next(h)) {
                        int end = 0;
                        if constexpr (!Io::k_decoding) {
                            const auto& ends = truth->face_patch[f].chord_ends;
                            end = mesh.to(h) == ends[0] || mesh.to(h) == ends[1] ? 1 : 0;
                        }
                        if (degree - i == static_cast<std::uint32_t>(2 - found))
                            end = 1;
                        else
                            ok = io.bit(models.chord_corner[found], end);
                        if (ok && end)
                            (found++ == 0 ? chord_a : chord_b) = h;
                    }
                    ok = ok && found == 2;
                }
                if (!ok) {
                    failed = true;
                    failure = "face symbols run past the chunk";
                    return;
                }
            }
            // A boundary centre whose hole edge has the positions of an earlier one's in this
            // chunk (the other half of a seam pair, decimation.hpp) says whether it also has
            // that one's residual, and then codes none.
            int same = 0;
            if (hole_edge != k_none) {
                if (const BoundaryTwins::Entry* twin = scratch.twins.find_or_add(
                        mesh.position(mesh.from(hole_edge)), mesh.position(mesh.to(hole_edge)))) {
                    if constexpr (!Io::k_decoding)
                        same = twin->residual == residual ? 1 : 0;
                    if (!io.bit(models.boundary_twin[0], same)) {
                        failed = true;
                        failure = "face symbols run past the chunk";
                        return;
                    }
                    if (same)
                        residual = twin->residual;
                }
            }
            if (!same) {
                if (!code_residual(io, models, mesh, gate, face_normal(), options,
                                   hole_edge != k_none || chord, scratch.laplacians, residual)) {
                    failed = true;
                    failure = "residual out of range";
                    return;
                }
                if (hole_edge != k_none)
                    scratch.twins.set_residual(residual);
            }
            content.patches.push_back({f, residual, hole_edge, chord_a, chord_b});
            if (chord)
                return;  // no re-edging: its edges carry no symbol
            std::optional<DVec3> centre;
            if (options.edge_angles) {
                const IVec3 at =
                    hole_edge == k_none ? face_barycentre(mesh, f) : edge_midpoint(mesh, hole_edge);
                centre = DVec3{};
                for (int k = 0; k < 3; ++k)
                    (*centre)[k] = static_cast<double>(at[k]) + static_cast<double>(residual[k]);
            }
            record_patch_edges(mesh, f, gate, predict, centre, patch_degree_group(degree), scratch);
        });
    if (failed)
        return corrupt(failure);

    // The edge symbols, in the order of the patch faces' conquest (see lod_chunk.hpp): each
    // patch face's edges from its gate, each edge at the first patch face that has it.
    // The records are read in order, but the degree of the face across and the encoder's truth
    // are one random read each: fetched 16 edges ahead (measured: encode 3% faster on both
    // 1M-face meshes).
    const std::size_t edges = scratch.patch_edges.size();
    for (std::size_t i = 0; i < edges; ++i) {
        const LodScratch::PatchEdge& e = scratch.patch_edges[i];
        if (i + k_edge_prefetch_distance < edges) {
            const LodScratch::PatchEdge& ahead = scratch.patch_edges[i + k_edge_prefetch_distance];
            __builtin_prefetch(&scratch.face_degree[ahead.across]);
            if constexpr (!Io::k_decoding)
                __builtin_prefetch(&truth->edge_inserted[ahead.halfedge >> 1]);
        }
        if (!code_edge(io, e, truth, predict, models, edge_means, content, scratch)) {
            failed = true;
            break;
        }
    }
    if (failed)
        return corrupt("edge symbols run past the chunk");
    return {};
}

template Status code_lod_chunk<LogWriter>(LogWriter&, const HalfedgeMesh&, std::span<const Index>,
                                          const LodTruth*, const LodCodingOptions&, std::uint64_t,
                                          LodModels&, LodContent&, LodScratch&);
template Status code_lod_chunk<SymbolReader>(SymbolReader&, const HalfedgeMesh&,
                                             std::span<const Index>, const LodTruth*,
                                             const LodCodingOptions&, std::uint64_t, LodModels&,
                                             LodContent&, LodScratch&);

void append_patch_rings(const HalfedgeMesh& mesh, std::span<const PatchResidual> patches,
                        std::span<const Index> names, PatchRings& rings) {
    for (const PatchResidual& p : patches) {
        if (p.chord_a != k_none) {
            rings.ids.push_back(names[mesh.to(p.chord_a)]);
            rings.ids.push_back(names[mesh.to(p.chord_b)]);
            rings.offsets.push_back(static_cast<std::uint32_t>(rings.ids.size()));
            continue;
        }
        const Index first = mesh.face_halfedge(p.face);
        Index h = first;
        do {
            rings.ids.push_back(names[mesh.to(h)]);
            h = mesh.next(h);
        } while (h != first);
        rings.offsets.push_back(static_cast<std::uint32_t>(rings.ids.size()));
    }
}

void append_base_rings(const HalfedgeMesh& mesh, std::span<const Index> vertex_of,
                       std::span<const Index> names, PatchRings& rings) {
    std::vector<Index> rank(mesh.vertex_slots(), k_none);
    for (Index d = 0; d < vertex_of.size(); ++d)
        rank[vertex_of[d]] = d;
    for (Index d = 0; d < vertex_of.size(); ++d) {
        const std::size_t before = rings.ids.size();
        const Index first = mesh.vertex_halfedge(vertex_of[d]);
        for (Index h = first; h != k_none;) {
            const Index u = mesh.to(h);
            if (rank[u] < d)
                rings.ids.push_back(names[u]);
            h = mesh.rotate(h);
            if (h == first)
                break;
        }
        if (rings.ids.size() == before && d > 0)
            rings.ids.push_back(names[vertex_of[d - 1]]);
        rings.offsets.push_back(static_cast<std::uint32_t>(rings.ids.size()));
    }
}

}  // namespace pmc::codec

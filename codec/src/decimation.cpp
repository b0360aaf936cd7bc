#include "decimation.hpp"

#include "geometry.hpp"

#include <algorithm>
#include <limits>
#include <vector>

namespace pmc::codec {
namespace {

class StepRunner {
  public:
    // With dry_run, nothing changes and the run stops once `limit` centres are found; with
    // give_up as well, also once it is unlikely to find them (see convex_step_pays()).
    StepRunner(HalfedgeMesh& mesh, DecimationState& state, ConvexOnly convex_only, bool dry_run,
               std::uint64_t limit, bool give_up = false)
        : m_mesh(mesh),
          m_state(state),
          m_convex_only(convex_only == ConvexOnly::yes),
          m_dry_run(dry_run),
          m_give_up(give_up),
          m_limit(limit) {}

    void run(std::span<const Index> departures) {
        const std::uint32_t step = m_state.step;
        auto& queue = m_state.queue;
        queue.clear();
        // A vertex is queued at most once: a later copy could only be met after the first had
        // marked it, and would be skipped, so the order of visits is that of queueing every
        // copy. This keeps the queue to one entry per vertex instead of one per edge.
        m_state.queued.reset(m_mesh.vertex_slots());
        for (const Index d : departures)
            enqueue(m_mesh.from(d));
        for (std::size_t head = 0; head < queue.size(); ++head) {
            const Index v = queue[head];
            if (m_state.vertex_mark[v] == step)
                continue;
            m_state.vertex_mark[v] = step;
            ++m_marked;
            if (can_be_centre(v)) {
                remove_centre(v);
                if (m_dry_run && m_dry_run_centres >= m_limit)
                    return;
            } else if (m_state.fixed[v] == k_vertex_copy && remove_seam_pair(v)) {
                if (m_dry_run && m_dry_run_centres >= m_limit)
                    return;
            } else {
                queue_neighbours(v);
            }
            if (m_give_up && behind_pace()) {
                m_gave_up = true;
                return;
            }
            // Long queues are compacted so memory stays O(vertices).
            if (head > (1u << 16) && head * 2 > queue.size()) {
                queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(head + 1));
                head = static_cast<std::size_t>(-1);
            }
        }
    }

    std::uint64_t dry_run_centres() const { return m_dry_run_centres; }
    bool gave_up() const { return m_gave_up; }

  private:
    // A quarter of the live vertices are marked (visited or locked), and the centres found
    // among them, extrapolated to all of them, fall short of 3/4 of the limit.
    bool behind_pace() const {
        __extension__ typedef unsigned __int128 Wide;  // the products need up to 66 bits
        const std::uint64_t live = m_mesh.live_vertices();
        return m_marked * 4 >= live &&
               Wide{m_dry_run_centres} * live * 4 < Wide{m_limit} * m_marked * 3;
    }

    void enqueue(Index w) {
        // The bit set first: it stays in cache, and most vertices offered are queued already
        // (each is offered by every neighbour), which spares their vertex_mark read.
        if (!m_state.queued.contains(w) && m_state.vertex_mark[w] != m_state.step) {
            m_state.queued.insert(w);
            m_state.queue.push_back(w);
        }
    }

    void queue_neighbours(Index v) {
        const Index h0 = m_mesh.vertex_halfedge(v);
        if (h0 == k_none)
            return;
        Index h = h0;
        do {
            enqueue(m_mesh.to(h));
            h = m_mesh.rotate(h);
        } while (h != h0);
    }

    bool can_be_centre(Index v) {
        if (m_state.fixed[v] != k_vertex_free && !(m_pairing && m_state.fixed[v] == k_vertex_copy))
            return false;
        if (m_state.quadrics != nullptr && m_state.cost[v] > m_state.max_cost)
            return false;
        const Index h0 = m_mesh.vertex_halfedge(v);
        if (h0 == k_none)
            return false;
        // Spokes, border vertices, and whether each face around v is a triangle (the hole's
        // slot counts as none: its corner is cut off by remove_centre(), not kept).
        m_spokes.clear();
        m_border.clear();
        m_triangle.clear();
        m_hole_slot = k_no_slot;
        Index h = h0;
        do {
            const bool hole = m_mesh.is_hole(m_mesh.face(h));
            if (hole) {
                if (!m_state.boundary_centres || m_hole_slot != k_no_slot)
                    return false;
                m_hole_slot = m_spokes.size();
            }
            m_spokes.push_back(h);
            m_border.push_back(m_mesh.to(h));
            m_triangle.push_back(!hole && m_mesh.next(m_mesh.next(m_mesh.next(h))) == h);
            h = m_mesh.rotate(h);
        } while (h != h0);
        const std::size_t d = m_spokes.size();
        m_chord = false;
        if (d == 2 && m_state.chords && !m_convex_only && !m_pairing)
            return chord_allowed(v);
        if (d < 3)
            return false;
        if (m_hole_slot != k_no_slot && !boundary_centre_allowed())
            return false;
        if (m_hole_slot != k_no_slot && m_state.quadrics != nullptr &&
            m_state.cost[v] > m_state.max_boundary_cost)
            return false;
        if (!border_stays_simple())
            return false;
        if (m_convex_only && d > 3 && !border_is_convex())
            return false;
        return true;
    }

    // The rules of a boundary centre (decimation.hpp) beyond those of any centre: its hole
    // keeps 3 corners or more, its neighbours on the hole are not vertices of the cut, and
    // (unless DecimationState::several_hole_edges) no edge of the future patch face but a-b
    // touches a hole. Work: O(valence), and at most 4 steps along the hole.
    bool boundary_centre_allowed() const {
        const std::size_t d = m_spokes.size();
        const Index a = m_border[m_hole_slot], b = m_border[(m_hole_slot + 1) % d];
        if (!m_pairing && (is_cut_vertex(m_state.fixed[a]) || is_cut_vertex(m_state.fixed[b])))
            return false;
        if (!has_corners(m_spokes[m_hole_slot], 4))
            return false;
        if (m_state.several_hole_edges)
            return true;
        // The patch face's edge across triangle i is that triangle's third edge; across a
        // larger face it is the edge re-edging inserts, with the rest of that face beyond it.
        for (std::size_t i = 0; i < d; ++i) {
            if (m_triangle[i] && m_mesh.is_hole(m_mesh.face(m_mesh.twin(m_mesh.next(m_spokes[i])))))
                return false;
        }
        return true;
    }

    // A vertex with two edges, a and b its neighbours (decimation.hpp's chord vertices): its
    // two faces merge into one (one face and its hole for an ear, whose hole gives up the
    // corner), with no re-edging. The merged face repeats no vertex and has at least 3; an ear's
    // hole keeps 3 corners, gains no edge a-b it already has, and its neighbours are not
    // vertices of the cut. Fills m_chord_face with the merged face's vertices. Work: O(degrees
    // of the two faces + valence of a).
    bool chord_allowed(Index v) {
        const Index a = m_border[0], b = m_border[1];
        m_chord_face.clear();
        if (m_hole_slot != k_no_slot) {
            if (is_cut_vertex(m_state.fixed[a]) || is_cut_vertex(m_state.fixed[b]))
                return false;
            if (m_state.quadrics != nullptr && m_state.cost[v] > m_state.max_boundary_cost)
                return false;
            const Index face_spoke = m_spokes[m_hole_slot == 0 ? 1 : 0];
            if (!has_corners(m_spokes[m_hole_slot], 4) || !has_corners(face_spoke, 4))
                return false;
            for (Index s = m_mesh.rotate(m_mesh.twin(m_spokes[0]));; s = m_mesh.rotate(s)) {
                if (m_mesh.to(s) == b)
                    return false;
                if (s == m_mesh.twin(m_spokes[0]))
                    break;
            }
            for (Index g = m_mesh.next(face_spoke); g != m_mesh.prev(face_spoke);
                 g = m_mesh.next(g))
                m_chord_face.push_back(m_mesh.to(g));
            m_chord_face.push_back(m_mesh.to(face_spoke));
            m_chord = true;
            return true;
        }
        const std::uint32_t tag = next_tag();
        for (Index g = m_mesh.next(m_spokes[0]); g != m_mesh.prev(m_spokes[0]);
             g = m_mesh.next(g)) {
            m_state.tag[m_mesh.to(g)] = tag;
            m_chord_face.push_back(m_mesh.to(g));
        }
        m_chord_face.push_back(a);
        for (Index g = m_mesh.next(m_spokes[1]); g != m_mesh.prev(m_spokes[1]);
             g = m_mesh.next(g)) {
            const Index u = m_mesh.to(g);
            if (u == a)
                break;
            if (m_state.tag[u] == tag)
                return false;
            m_chord_face.push_back(u);
        }
        if (m_chord_face.size() < 3)
            return false;
        m_chord = true;
        return true;
    }

    // The scratch can_be_centre() fills, saved while the other half of a seam pair is tested.
    struct Candidate {
        std::vector<Index> spokes, border;
        std::vector<std::uint8_t> triangle;
        std::size_t hole_slot = k_no_slot;
    };
    void save(Candidate& c) const {
        c.spokes = m_spokes;
        c.border = m_border;
        c.triangle = m_triangle;
        c.hole_slot = m_hole_slot;
    }
    void load(const Candidate& c) {
        m_spokes = c.spokes;
        m_border = c.border;
        m_triangle = c.triangle;
        m_hole_slot = c.hole_slot;
    }

    // A seam pair (decimation.hpp): v, a copy with exactly one partner w, goes with w in the
    // same step as two boundary centres, when each could be a centre were it not a copy, their
    // neighbours on their holes have each other's positions (so the new hole edges coincide,
    // and the residuals, from their midpoints, are equal), their borders share no vertex (so
    // removing one changes nothing the other's tests read) and a hole they share keeps 3
    // corners after both. Removes both and returns true, or changes nothing. Positions, not
    // partners, decide the neighbours: a neighbour where seams meet is a copy with several
    // others, and boundary vertices are not lifted, so copies keep their vertex's position.
    bool remove_seam_pair(Index v) {
        if (!m_state.boundary_centres || v >= m_state.partner.size())
            return false;
        const Index w = m_state.partner[v];
        if (w == k_none || m_state.vertex_mark[w] == m_state.step)
            return false;
        m_pairing = true;
        const bool w_ok = can_be_centre(w) && m_hole_slot != k_no_slot;
        if (w_ok)
            save(m_pair);
        const bool v_ok = w_ok && can_be_centre(v) && m_hole_slot != k_no_slot;
        m_pairing = false;
        if (!v_ok)
            return false;
        auto hole_neighbours = [](const Candidate& c) {
            const std::size_t d = c.border.size();
            return std::pair<Index, Index>{c.border[c.hole_slot], c.border[(c.hole_slot + 1) % d]};
        };
        save(m_first);
        const auto [av, bv] = hole_neighbours(m_first);
        const auto [aw, bw] = hole_neighbours(m_pair);
        auto same = [&](Index x, Index y) { return m_mesh.position(x) == m_mesh.position(y); };
        if (!((same(av, aw) && same(bv, bw)) || (same(av, bw) && same(bv, aw))))
            return false;
        const std::uint32_t tag = next_tag();
        m_state.tag[w] = tag;
        for (const Index a : m_pair.border)
            m_state.tag[a] = tag;
        if (m_state.tag[v] == tag)
            return false;
        for (const Index a : m_first.border) {
            if (m_state.tag[a] == tag)
                return false;
        }
        const Index hole_v = m_mesh.face(m_first.spokes[m_first.hole_slot]);
        const Index hole_w = m_mesh.face(m_pair.spokes[m_pair.hole_slot]);
        if (hole_v == hole_w && !has_corners(m_mesh.face_halfedge(hole_v), 5))
            return false;
        remove_centre(v);
        load(m_pair);
        m_marked += m_state.vertex_mark[w] != m_state.step;
        m_state.vertex_mark[w] = m_state.step;
        remove_centre(w);
        return true;
    }

    // Whether the face of halfedge h has at least n corners; at most n steps along it (a hole
    // can be a long loop).
    bool has_corners(Index h, int n) const {
        int corners = 1;
        for (Index g = m_mesh.next(h); g != h && corners < n; g = m_mesh.next(g))
            ++corners;
        return corners >= n;
    }

    // A tag value no vertex has yet in m_state.tag (for sets of a few vertices).
    std::uint32_t next_tag() {
        if (++m_state.tag_value == 0) {
            std::fill(m_state.tag.begin(), m_state.tag.end(), 0);
            m_state.tag_value = 1;
        }
        return m_state.tag_value;
    }

    // face(spoke i) lies between border vertices i and i+1. Border vertex i keeps exactly its two
    // patch neighbours: the existing edges it has to other border vertices must be exactly
    // those of its triangle faces around v (the others are inserted by re-edging).
    bool border_stays_simple() {
        const std::uint32_t tag = next_tag();
        for (const Index a : m_border)
            m_state.tag[a] = tag;
        const std::size_t d = m_border.size();
        for (std::size_t i = 0; i < d; ++i) {
            const bool after = m_triangle[i], before = m_triangle[i == 0 ? d - 1 : i - 1];
            const Index o = m_mesh.twin(m_spokes[i]);  // a -> v
            if (after && before) {
                // Both faces at the spoke are triangles, so the two outgoing edges next to
                // a -> v in a's ring lead to the patch neighbours a(i+1) and a(i-1): they are
                // the expected two, and any other border vertex in the ring fails the test.
                // Skipping the three known edges halves the walk on triangle meshes.
                for (Index s = m_mesh.rotate(m_mesh.rotate(o)); m_mesh.rotate(s) != o;
                     s = m_mesh.rotate(s)) {
                    if (m_state.tag[m_mesh.to(s)] == tag)  // the centre is never tagged
                        return false;
                }
                continue;
            }
            const int expected = (after ? 1 : 0) + (before ? 1 : 0);
            int found = 0;
            for (Index s = m_mesh.rotate(o); s != o; s = m_mesh.rotate(s)) {
                if (m_state.tag[m_mesh.to(s)] == tag && ++found > expected)
                    return false;
            }
        }
        return true;
    }

    bool border_is_convex() {
        const std::size_t d = m_border.size();
        // The border's positions, read once (d is small: a vertex's valence).
        m_points.resize(d);
        for (std::size_t i = 0; i < d; ++i)
            m_points[i] = to_double(m_mesh.position(m_border[i]));
        DVec3 n{0, 0, 0};
        for (std::size_t i = 0; i < d; ++i) {
            const DVec3& p = m_points[i];
            const DVec3& q = m_points[i + 1 == d ? 0 : i + 1];
            n[0] += (p[1] - q[1]) * (p[2] + q[2]);
            n[1] += (p[2] - q[2]) * (p[0] + q[0]);
            n[2] += (p[0] - q[0]) * (p[1] + q[1]);
        }
        for (std::size_t i = 0; i < d; ++i) {
            const DVec3& a = m_points[i];
            const DVec3& b = m_points[(i + 1) % d];
            const DVec3& c = m_points[(i + 2) % d];
            const DVec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            const DVec3 w{c[0] - b[0], c[1] - b[1], c[2] - b[2]};
            const double turn = (u[1] * w[2] - u[2] * w[1]) * n[0] +
                                (u[2] * w[0] - u[0] * w[2]) * n[1] +
                                (u[0] * w[1] - u[1] * w[0]) * n[2];
            if (turn < 0)
                return false;
        }
        return true;
    }

    // Centre v's patch, its residual against `prediction`, added to the lifting sums of the
    // vertices of its future patch face (when the step lifts).
    Patch make_patch(Index v, const IVec3& prediction, std::span<const Index> face_vertices) {
        Patch patch;
        patch.centre = v;
        for (int k = 0; k < 3; ++k)
            patch.residual[k] = m_mesh.position(v)[k] - prediction[k];
        if (m_state.lift_sums != nullptr) {
            for (const Index a : face_vertices) {
                auto& acc = (*m_state.lift_sums)[a];
                for (int k = 0; k < 3; ++k)
                    acc[k] += patch.residual[k];
            }
        }
        return patch;
    }

    void remove_centre(Index v) {
        if (m_chord) {
            remove_chord(v);
            return;
        }
        if (m_dry_run) {  // lock and queue as a removal would, change nothing
            ++m_dry_run_centres;
            for (const Index a : m_border) {
                m_marked += m_state.vertex_mark[a] != m_state.step;
                m_state.vertex_mark[a] = m_state.step;
            }
            for (const Index a : m_border)
                queue_neighbours(a);
            return;
        }
        const std::size_t d = m_border.size();
        const bool boundary = m_hole_slot != k_no_slot;
        // Residual against the barycentre of the future patch face (Equation 1), or for a
        // boundary centre the midpoint of its hole edge, as the decoder predicts them.
        IVec3 prediction;
        if (boundary) {
            prediction = midpoint(m_mesh.position(m_border[m_hole_slot]),
                                  m_mesh.position(m_border[(m_hole_slot + 1) % d]));
        } else {
            std::int64_t sum[3] = {0, 0, 0};
            for (const Index a : m_border) {
                for (int k = 0; k < 3; ++k)
                    sum[k] += m_mesh.position(a)[k];
            }
            for (int k = 0; k < 3; ++k)
                prediction[k] =
                    static_cast<std::int32_t>(div_round(sum[k], static_cast<std::int64_t>(d)));
        }
        Patch patch = make_patch(v, prediction, m_border);
        // Re-edging: cut the triangle (a_i+1, v, a_i) off every larger face around v. The
        // hole's corner is cut off the same way, but its edge a-b is no inserted edge: it stays
        // between the patch face and the hole, and the decoder knows it without a symbol.
        m_inserted.clear();
        Index hole_edge = k_none;
        for (std::size_t i = 0; i < d; ++i) {
            if (i == m_hole_slot)
                hole_edge = m_mesh.split_corner(m_mesh.prev(m_spokes[i])) >> 1;
            else if (!m_triangle[i])
                m_inserted.push_back(m_mesh.split_corner(m_mesh.prev(m_spokes[i])));
        }
        if (!m_inserted.empty() || boundary) {
            fit_state(m_mesh, m_state);
            for (const Index inserted : m_inserted)
                m_state.edge_inserted[inserted >> 1] = m_state.step;
        }
        patch.face = m_mesh.remove_vertex(v, m_spokes);
        if (m_state.quadrics != nullptr)
            hand_on_quadric(v, m_border, *m_state.quadrics);
        auto& patches = m_state.result.patches;
        m_state.face_patch[patch.face] = {m_state.step, static_cast<Index>(patches.size()),
                                          patch.residual, boundary, hole_edge};
        patches.push_back(patch);
        for (const Index a : m_border)
            m_state.vertex_mark[a] = m_state.step;
        for (const Index a : m_border)
            queue_neighbours(a);
    }

    // Removes chord vertex v (chord_allowed() said yes): its residual is taken against the
    // midpoint of its neighbours a and b, and every vertex of the merged face is locked.
    void remove_chord(Index v) {
        if (m_dry_run) {
            ++m_dry_run_centres;
        } else {
            const bool ear = m_hole_slot != k_no_slot;
            const Index a = m_border[0], b = m_border[1];
            Patch patch =
                make_patch(v, midpoint(m_mesh.position(a), m_mesh.position(b)), m_chord_face);
            Index hole_edge = k_none;
            if (ear) {
                hole_edge = m_mesh.split_corner(m_mesh.prev(m_spokes[m_hole_slot])) >> 1;
                fit_state(m_mesh, m_state);
            }
            patch.face = m_mesh.remove_vertex_of_polygons(v, m_spokes);
            if (m_state.quadrics != nullptr)
                hand_on_quadric(v, m_border, *m_state.quadrics);
            auto& patches = m_state.result.patches;
            PatchMark& mark = m_state.face_patch[patch.face];
            mark = {m_state.step, static_cast<Index>(patches.size()), patch.residual, ear,
                    hole_edge};
            mark.chord = true;
            mark.chord_ends = {a, b};
            patches.push_back(patch);
            ++m_state.result.chords;
            m_state.result.ears += ear ? 1 : 0;
        }
        for (const Index u : m_chord_face) {
            m_marked += m_state.vertex_mark[u] != m_state.step;
            m_state.vertex_mark[u] = m_state.step;
        }
        for (const Index u : m_chord_face)
            queue_neighbours(u);
    }

    HalfedgeMesh& m_mesh;
    DecimationState& m_state;
    bool m_convex_only;
    bool m_dry_run;
    bool m_give_up;
    bool m_gave_up = false;
    std::uint64_t m_limit;
    std::uint64_t m_dry_run_centres = 0;
    std::uint64_t m_marked = 0;  // vertices marked this step (dry runs count the locks)
    static constexpr std::size_t k_no_slot = static_cast<std::size_t>(-1);
    std::vector<Index> m_spokes, m_border, m_inserted;
    std::size_t m_hole_slot = k_no_slot;  // the spoke whose face is a hole, if any
    bool m_pairing = false;               // testing a seam pair's halves (remove_seam_pair())
    Candidate m_pair, m_first;
    std::vector<DVec3> m_points;
    std::vector<std::uint8_t> m_triangle;
    bool m_chord = false;             // can_be_centre() found a chord vertex (chord_allowed())
    std::vector<Index> m_chord_face;  // then: the vertices of its merged face
};

}  // namespace

void measure_removal_costs(const HalfedgeMesh& mesh, DecimationState& state, double share) {
    fit_state(mesh, state);
    std::vector<float> costs;
    costs.reserve(mesh.live_vertices());
    std::vector<Index> border;
    for (Index v = 0; v < mesh.vertex_slots(); ++v) {
        state.cost[v] = std::numeric_limits<float>::infinity();
        const Index h0 = mesh.vertex_halfedge(v);
        // A copy may go only with its partner (a seam pair), and is measured for that.
        const bool pairable = state.fixed[v] == k_vertex_copy && v < state.partner.size() &&
                              state.partner[v] != k_none;
        if (h0 == k_none || (state.fixed[v] != k_vertex_free && !pairable))
            continue;
        border.clear();
        std::size_t hole_slot = border.max_size(), holes = 0;
        Index h = h0;
        do {
            if (mesh.is_hole(mesh.face(h))) {
                hole_slot = border.size();
                ++holes;
            }
            border.push_back(mesh.to(h));
            h = mesh.rotate(h);
        } while (h != h0);
        if (border.size() < 3 || holes > (state.boundary_centres ? 1 : 0))
            continue;
        if (holes == 0) {
            state.cost[v] = static_cast<float>(removal_cost(mesh, v, border, *state.quadrics));
        } else {
            const Index a = border[hole_slot], b = border[(hole_slot + 1) % border.size()];
            state.cost[v] =
                static_cast<float>(boundary_removal_cost(mesh, v, a, b, *state.quadrics));
        }
        costs.push_back(state.cost[v]);
    }
    if (costs.empty()) {
        state.max_cost = 0;
        return;
    }
    const auto at = std::min(costs.size() - 1,
                             static_cast<std::size_t>(share * static_cast<double>(costs.size())));
    std::nth_element(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(at), costs.end());
    state.max_cost = costs[at];
}

void fit_state(const HalfedgeMesh& mesh, DecimationState& state) {
    if (state.lift_sums != nullptr && state.lift_sums->size() < mesh.vertex_slots())
        state.lift_sums->resize(mesh.vertex_slots(), {0, 0, 0});
    if (state.vertex_mark.size() < mesh.vertex_slots()) {
        state.vertex_mark.resize(mesh.vertex_slots(), 0);
        state.fixed.resize(mesh.vertex_slots(), 0);
        state.tag.resize(mesh.vertex_slots(), 0);
    }
    if (!state.partner.empty() && state.partner.size() < mesh.vertex_slots())
        state.partner.resize(mesh.vertex_slots(), k_none);
    if (state.quadrics != nullptr && state.cost.size() < mesh.vertex_slots())
        state.cost.resize(mesh.vertex_slots(), 0);
    if (state.face_patch.size() < mesh.face_slots()) {
        const std::size_t n = mesh.face_slots() + mesh.face_slots() / 2 + 16;
        state.face_patch.resize(n);
    }
    if (state.edge_inserted.size() < mesh.halfedge_slots() / 2) {
        const std::size_t n = mesh.halfedge_slots() / 2 + mesh.halfedge_slots() / 4 + 16;
        state.edge_inserted.resize(n, 0);
    }
}

const DecimationResult& decimation_step(HalfedgeMesh& mesh, std::span<const Index> departures,
                                        DecimationState& state, ConvexOnly convex_only) {
    ++state.step;
    fit_state(mesh, state);
    state.result.patches.clear();
    state.result.chords = state.result.ears = 0;
    StepRunner runner(mesh, state, convex_only, false, 0);
    runner.run(departures);
    return state.result;
}

std::uint64_t count_centres(HalfedgeMesh& mesh, std::span<const Index> departures,
                            DecimationState& state, ConvexOnly convex_only, std::uint64_t limit) {
    ++state.step;
    fit_state(mesh, state);
    StepRunner runner(mesh, state, convex_only, true, limit);
    runner.run(departures);
    return runner.dry_run_centres();
}

bool convex_step_pays(HalfedgeMesh& mesh, std::span<const Index> departures, DecimationState& state,
                      std::uint64_t needed) {
    ++state.step;
    fit_state(mesh, state);
    StepRunner runner(mesh, state, ConvexOnly::yes, true, needed, true);
    runner.run(departures);
    return !runner.gave_up() && runner.dry_run_centres() >= needed;
}

}  // namespace pmc::codec

// The manifold validator (validate.hpp). It never builds a map per edge: corners (a face's
// directed edges, identified by their position in face_indices) are bucketed by their origin
// vertex with a counting sort, each bucket sorted by target. Every entry also records the
// corner before it in its face (the one that ends at the bucket's vertex) and that corner's
// origin, so a vertex's bucket alone tells which corners run into it and from where: the edge
// checks, the twins and the fan count are then worked out one bucket at a time, reading no
// other vertex's corners (random reads into the corner arrays were most of the validator's
// time on meshes whose vertex numbering follows no face order). Everything is O(corners log
// valence) time and O(corners) memory, deterministic, and independent of the order vertices
// are numbered in.
//
// Order of checks: element rules first (invalid_mesh: offsets, indices, degree, repeated
// vertices, coordinates), then edges (non_manifold: three or more faces on an edge, then two
// faces using it in the same direction), then vertex fans (non_manifold). Each message names
// the first offender (the one met first in face order, or the lowest vertex) and counts the
// rest of its kind.

#include "pmc/codec/validate.hpp"

#include "attribute_plan.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "corner_twins.hpp"
#include "large_array.hpp"

namespace pmc {

namespace {

constexpr std::uint32_t k_none = std::numeric_limits<std::uint32_t>::max();

// Per-corner and per-vertex arrays: tens of megabytes on meshes of millions of faces, so they
// come from huge pages (large_array.hpp), as the codec's own arrays do.
template <typename T>
using Array = codec::LargeVector<T>;

std::string prefixed(const std::string& name, const std::string& message) {
    return name.empty() ? message : name + ": " + message;
}

std::string and_more(std::uint64_t total, const std::string& what) {
    if (total <= 1)
        return {};
    return "; " + std::to_string(total - 1) + " more " + what;
}

// The first offender of one kind, in words, and how many there are.
struct Tally {
    std::uint64_t count = 0;
    std::string first;

    template <typename Describe>
    void add(Describe describe) {
        if (count++ == 0)
            first = describe();
    }
    std::string message(const std::string& kind) const { return first + and_more(count, kind); }
};

// --- element rules (invalid_mesh) -------------------------------------------------------------

Status check_offsets(const Mesh& mesh, const std::string& name) {
    const auto& offsets = mesh.face_offsets;
    if (offsets.empty() || offsets.front() != 0 || offsets.back() != mesh.face_indices.size()) {
        return make_error(ErrorCode::invalid_mesh,
                          prefixed(name,
                                   "face offsets are malformed (they must start at 0 and "
                                   "end at the number of face indices)"));
    }
    for (std::size_t f = 0; f + 1 < offsets.size(); ++f) {
        if (offsets[f + 1] < offsets[f]) {
            return make_error(ErrorCode::invalid_mesh,
                              prefixed(name, "face offsets decrease at face " + std::to_string(f)));
        }
    }
    return {};
}

const char* non_finite_word(const Vec3d& p) {
    for (const double c : p) {
        if (std::isnan(c))
            return "a NaN";
    }
    return "an infinite";
}

struct ElementFindings {
    Tally out_of_range;
    Tally too_small;
    Tally repeats;
    Tally non_finite;
};

// Which face rules apply: every archived mesh's (indices in range), or also the surface's.
enum class FaceRules { indices, surface };

void check_faces(const Mesh& mesh, FaceRules rules, ElementFindings& findings) {
    const std::size_t vertex_count = mesh.vertex_count();
    const bool surface = rules == FaceRules::surface;
    // seen[v] == f + 1 while face f is being checked: a repeat costs O(1) to find.
    Array<std::uint32_t> seen(vertex_count, 0);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        if (surface && face.size() < 3) {
            findings.too_small.add([&] {
                return "face " + std::to_string(f) + " has " + std::to_string(face.size()) +
                       " vertices (at least 3 are needed)";
            });
        }
        const auto stamp = static_cast<std::uint32_t>(f + 1);
        bool repeated = false;
        for (const std::uint32_t v : face) {
            if (v >= vertex_count) {
                findings.out_of_range.add([&] {
                    return "face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                           ", out of range (" + std::to_string(vertex_count) + " vertices)";
                });
                break;
            }
            if (surface && seen[v] == stamp && !repeated) {
                repeated = true;
                findings.repeats.add([&] {
                    return "face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                           " twice";
                });
            }
            seen[v] = stamp;
        }
    }
}

// Lines and points: offsets well formed, indices in range (counted as out-of-range faces'
// kind would mislead, so they have their own message).
Status check_lines_and_points(const Mesh& mesh, const std::string& name) {
    const auto& offsets = mesh.line_offsets;
    if (offsets.empty() || offsets.front() != 0 || offsets.back() != mesh.line_indices.size() ||
        std::adjacent_find(offsets.begin(), offsets.end(), std::greater<>()) != offsets.end()) {
        return make_error(ErrorCode::invalid_mesh, prefixed(name, "line offsets are malformed"));
    }
    const std::size_t vertex_count = mesh.vertex_count();
    for (std::size_t l = 0; l < mesh.line_count(); ++l) {
        for (const std::uint32_t v : mesh.line(l)) {
            if (v >= vertex_count) {
                return make_error(ErrorCode::invalid_mesh,
                                  prefixed(name, "line " + std::to_string(l) + " uses vertex " +
                                                     std::to_string(v) + ", out of range (" +
                                                     std::to_string(vertex_count) + " vertices)"));
            }
        }
    }
    for (std::size_t i = 0; i < mesh.point_indices.size(); ++i) {
        const std::uint32_t v = mesh.point_indices[i];
        if (v >= vertex_count) {
            return make_error(ErrorCode::invalid_mesh,
                              prefixed(name, "point " + std::to_string(i) + " is vertex " +
                                                 std::to_string(v) + ", out of range (" +
                                                 std::to_string(vertex_count) + " vertices)"));
        }
    }
    return {};
}

void check_coordinates(const Mesh& mesh, ElementFindings& findings) {
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const Vec3d& p = mesh.positions[v];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
            findings.non_finite.add([&] {
                return "vertex " + std::to_string(v) + " has " + non_finite_word(p) + " coordinate";
            });
        }
    }
}

Status check_elements(const Mesh& mesh, const std::string& name, FaceRules rules) {
    PMC_TRY(check_offsets(mesh, name));
    if (mesh.vertex_count() > k_none) {
        return make_error(ErrorCode::invalid_mesh,
                          prefixed(name, "more vertices than 32-bit indices can name"));
    }
    ElementFindings findings;
    check_faces(mesh, rules, findings);
    check_coordinates(mesh, findings);
    const std::pair<const Tally*, const char*> kinds[] = {
        {&findings.out_of_range, "faces with out-of-range vertices"},
        {&findings.too_small, "faces with fewer than 3 vertices"},
        {&findings.repeats, "faces that repeat a vertex"},
        {&findings.non_finite, "vertices with non-finite coordinates"},
    };
    for (const auto& [tally, kind] : kinds) {
        if (tally->count > 0) {
            return make_error(ErrorCode::invalid_mesh, prefixed(name, tally->message(kind)));
        }
    }
    return {};
}

// --- corners and their twins ------------------------------------------------------------------

// Corner `corner` runs from the bucket's vertex v to `target`; `in_corner` is the corner before
// it in its face, which runs from `source` to v.
struct OutCorner {
    std::uint32_t target;
    std::uint32_t source;
    std::uint32_t corner;  // position in face_indices; its origin is face_indices[corner]
    std::uint32_t in_corner;
};

// out[out_start[v] .. out_start[v + 1]) are v's corners, by target, then by corner.
struct CornerTable {
    static constexpr std::size_t k_small_bucket = 16;  // buckets up to this size are scanned

    Array<std::uint32_t> out_start;
    Array<OutCorner> out;
    Array<std::uint32_t> twin;  // the one opposite corner of a manifold edge, or k_none
};

std::uint32_t face_of(const Mesh& mesh, std::uint32_t corner) {
    const auto it = std::upper_bound(mesh.face_offsets.begin(), mesh.face_offsets.end(), corner);
    return static_cast<std::uint32_t>(it - mesh.face_offsets.begin() - 1);
}

// Where corner c ends (for messages: finds c's face by a binary search).
std::uint32_t corner_target(const Mesh& mesh, std::uint32_t c) {
    const std::uint32_t f = face_of(mesh, c);
    const std::uint32_t next = c + 1 == mesh.face_offsets[f + 1] ? mesh.face_offsets[f] : c + 1;
    return mesh.face_indices[next];
}

CornerTable build_corner_table(const Mesh& mesh) {
    const std::size_t corner_count = mesh.face_indices.size();
    CornerTable table;
    table.out_start.assign(mesh.vertex_count() + 1, 0);
    for (const std::uint32_t v : mesh.face_indices)
        ++table.out_start[v + 1];
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        table.out_start[v + 1] += table.out_start[v];
    }
    table.out.assign(corner_count, OutCorner{});
    Array<std::uint32_t> fill(table.out_start.begin(), table.out_start.end() - 1);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const std::uint32_t begin = mesh.face_offsets[f];
        const std::uint32_t end = mesh.face_offsets[f + 1];
        for (std::uint32_t c = begin, before = end - 1; c < end; before = c++) {
            const std::uint32_t after = c + 1 == end ? begin : c + 1;
            table.out[fill[mesh.face_indices[c]]++] = {mesh.face_indices[after],
                                                       mesh.face_indices[before], c, before};
        }
    }
    // Faces are filled in order, so every bucket is already sorted by corner: a stable sort by
    // target leaves each run of one target sorted by corner.
    const auto by_target = [](const OutCorner& a, const OutCorner& b) {
        return a.target < b.target;
    };
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const auto begin = table.out.begin() + table.out_start[v];
        const auto end = table.out.begin() + table.out_start[v + 1];
        if (static_cast<std::size_t>(end - begin) > CornerTable::k_small_bucket) {
            std::stable_sort(begin, end, by_target);
            continue;
        }
        // Insertion sort (stable): a bucket holds a vertex's valence or so, where a library
        // sort's set-up costs more than the sorting.
        for (auto i = begin + (begin != end); i < end; ++i) {
            const OutCorner x = *i;
            auto j = i;
            for (; j != begin && by_target(x, *(j - 1)); --j)
                *j = *(j - 1);
            *j = x;
        }
    }
    table.twin.assign(corner_count, k_none);
    return table;
}

// The edge offender met first in face order (lowest corner), kept with what its message needs.
struct EdgeOffense {
    std::uint64_t count = 0;
    std::uint32_t corner = k_none;
    std::uint32_t uses = 0;
    std::uint32_t other_corner = k_none;  // misoriented: the second corner in the same direction

    void add(std::uint32_t first_corner, std::uint32_t edge_uses, std::uint32_t second) {
        ++count;
        if (first_corner < corner) {
            corner = first_corner;
            uses = edge_uses;
            other_corner = second;
        }
    }
};

struct EdgeFindings {
    EdgeOffense nonmanifold;
    EdgeOffense misoriented;
    std::uint64_t boundary_edges = 0;
};

struct FanFindings {
    Tally nonmanifold;
    std::uint64_t unused_vertices = 0;
};

// The entries of one vertex's bucket whose corner follows a corner from w (w -> v): how
// many, the first of them in bucket order, and the lowest corner w -> v among them.
struct FromRun {
    std::uint32_t count = 0;
    std::uint32_t entry = k_none;
    std::uint32_t lowest_in_corner = k_none;
};

// One vertex's bucket, looked up by source. Small buckets are scanned whole for each lookup
// (they fit a few cache lines); larger ones get an index sorted by source.
class BucketBySource {
  public:
    void load(std::span<const OutCorner> bucket) {
        m_bucket = bucket;
        if (bucket.size() <= CornerTable::k_small_bucket)
            return;
        m_order.resize(bucket.size());
        for (std::uint32_t i = 0; i < bucket.size(); ++i)
            m_order[i] = i;
        std::sort(m_order.begin(), m_order.end(), [&](std::uint32_t a, std::uint32_t b) {
            return bucket[a].source != bucket[b].source ? bucket[a].source < bucket[b].source
                                                        : a < b;
        });
    }
    FromRun from(std::uint32_t w) const {
        FromRun run;
        auto take = [&](std::uint32_t e) {
            if (run.count++ == 0)
                run.entry = e;
            run.lowest_in_corner = std::min(run.lowest_in_corner, m_bucket[e].in_corner);
        };
        if (m_bucket.size() <= CornerTable::k_small_bucket) {
            for (std::uint32_t e = 0; e < m_bucket.size(); ++e) {
                if (m_bucket[e].source == w)
                    take(e);
            }
            return run;
        }
        auto it = std::lower_bound(
            m_order.begin(), m_order.end(), w,
            [&](std::uint32_t e, std::uint32_t t) { return m_bucket[e].source < t; });
        for (; it != m_order.end() && m_bucket[*it].source == w; ++it)
            take(*it);
        return run;
    }

  private:
    std::span<const OutCorner> m_bucket;
    std::vector<std::uint32_t> m_order;
};

// Every vertex's edges and fan from its own bucket. Corner w -> v is the in_corner of the
// bucket entry whose source is w, so edge {v, w} is used forward by the entries with target w
// and backward by those with source w. Each undirected edge is classified once, from its
// smaller end (or from v when no corner runs w -> v), and the twins of manifold edges are
// linked. Around v, corner c (v -> w) is followed by the next face's corner out of v: the one
// after the corner w -> v, i.e. the entry whose source is w, when edge {v, w} is manifold. That
// map is injective, so v's corners form chains and cycles; v is manifold when they form
// exactly one: one chain (a boundary vertex) or one cycle.
void classify_edges_and_fans(const Mesh& mesh, CornerTable& table, EdgeFindings& edges,
                             FanFindings& fans) {
    BucketBySource by_source;
    std::vector<std::uint32_t> successor;
    std::vector<std::uint8_t> flags;
    constexpr std::uint8_t k_has_predecessor = 1;
    constexpr std::uint8_t k_visited = 2;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        const std::span<const OutCorner> bucket(table.out.data() + table.out_start[v],
                                                table.out_start[v + 1] - table.out_start[v]);
        if (bucket.empty()) {
            ++fans.unused_vertices;
            continue;
        }
        by_source.load(bucket);
        successor.assign(bucket.size(), k_none);
        flags.assign(bucket.size(), 0);
        std::size_t i = 0;
        while (i < bucket.size()) {
            const std::uint32_t w = bucket[i].target;
            std::size_t j = i;
            while (j < bucket.size() && bucket[j].target == w)
                ++j;
            const FromRun back = by_source.from(w);
            const auto forward = static_cast<std::uint32_t>(j - i);
            const std::uint32_t backward = back.count;
            if (forward == 1 && backward == 1) {
                successor[i] = back.entry;
                flags[back.entry] |= k_has_predecessor;
            }
            if (v < w || backward == 0) {
                // Runs are sorted by corner.
                const std::uint32_t first = std::min(bucket[i].corner, back.lowest_in_corner);
                const std::uint32_t uses = forward + backward;
                if (uses >= 3) {
                    edges.nonmanifold.add(first, uses, k_none);
                } else if (uses == 2 && forward == 2) {
                    edges.misoriented.add(bucket[i].corner, 2, bucket[i + 1].corner);
                } else if (uses == 1) {
                    ++edges.boundary_edges;
                } else {
                    const std::uint32_t c = bucket[i].corner;
                    const std::uint32_t t = bucket[back.entry].in_corner;
                    table.twin[c] = t;
                    table.twin[t] = c;
                }
            }
            i = j;
        }
        std::uint64_t fan_count = 0;
        auto walk = [&](std::uint32_t e) {
            ++fan_count;
            for (; e != k_none && !(flags[e] & k_visited); e = successor[e])
                flags[e] |= k_visited;
        };
        for (std::uint32_t e = 0; e < bucket.size(); ++e) {  // chains, from their first corner
            if (!(flags[e] & k_has_predecessor))
                walk(e);
        }
        for (std::uint32_t e = 0; e < bucket.size(); ++e) {  // what is left lies on cycles
            if (!(flags[e] & k_visited))
                walk(e);
        }
        if (fan_count > 1) {
            fans.nonmanifold.add([&] {
                return "vertex " + std::to_string(v) + " joins " + std::to_string(fan_count) +
                       " separate fans of faces (a non-manifold \"bow-tie\" vertex)";
            });
        }
    }
}

std::string edge_words(const Mesh& mesh, std::uint32_t corner) {
    return "edge (" + std::to_string(mesh.face_indices[corner]) + ", " +
           std::to_string(corner_target(mesh, corner)) + ")";
}

std::string nonmanifold_edge_message(const Mesh& mesh, const EdgeOffense& offense) {
    return edge_words(mesh, offense.corner) + " is used by " + std::to_string(offense.uses) +
           " faces" + and_more(offense.count, "non-manifold edges");
}

std::string misoriented_edge_message(const Mesh& mesh, const EdgeOffense& offense) {
    return edge_words(mesh, offense.corner) + " is used in the same direction by faces " +
           std::to_string(face_of(mesh, offense.corner)) + " and " +
           std::to_string(face_of(mesh, offense.other_corner)) + " (inconsistent orientation)" +
           and_more(offense.count, "misoriented edges");
}

// --- statistics of a valid mesh ---------------------------------------------------------------

// On a manifold mesh every boundary vertex has exactly one outgoing boundary corner, so
// "origin -> target of the boundary corner" is a permutation of the boundary vertices whose
// cycles are the boundary loops.
std::uint64_t count_boundary_loops(const Mesh& mesh, const CornerTable& table) {
    Array<std::uint32_t> boundary_next(mesh.vertex_count(), k_none);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const std::uint32_t begin = mesh.face_offsets[f];
        const std::uint32_t end = mesh.face_offsets[f + 1];
        for (std::uint32_t c = begin; c < end; ++c) {
            // Only called on manifold meshes, where a corner without a twin is a boundary edge.
            if (table.twin[c] == k_none)
                boundary_next[mesh.face_indices[c]] =
                    mesh.face_indices[c + 1 == end ? begin : c + 1];
        }
    }
    std::uint64_t loops = 0;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        if (boundary_next[v] == k_none)
            continue;
        ++loops;
        for (std::uint32_t w = v; boundary_next[w] != k_none;) {
            const std::uint32_t n = boundary_next[w];
            boundary_next[w] = k_none;
            w = n;
        }
    }
    return loops;
}

std::uint32_t find_root(Array<std::uint32_t>& parent, std::uint32_t x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];  // path halving
        x = parent[x];
    }
    return x;
}

// Components of faces; on a manifold mesh, faces sharing a vertex are joined through edges.
std::uint64_t count_components(const Mesh& mesh, const CornerTable& table) {
    Array<std::uint32_t> parent(mesh.vertex_count());
    for (std::uint32_t v = 0; v < parent.size(); ++v)
        parent[v] = v;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        const std::uint32_t root = find_root(parent, face[0]);
        for (const std::uint32_t v : face.subspan(1))
            parent[find_root(parent, v)] = root;
    }
    std::uint64_t components = 0;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        if (table.out_start[v + 1] > table.out_start[v] && find_root(parent, v) == v) {
            ++components;
        }
    }
    return components;
}

std::string also_found(const EdgeFindings& edges, const FanFindings& fans, bool skip_misoriented) {
    std::string extra;
    auto add = [&extra](std::uint64_t count, const char* what) {
        if (count == 0)
            return;
        extra += extra.empty() ? " (also " : ", ";
        extra += std::to_string(count) + " " + what;
    };
    if (!skip_misoriented)
        add(edges.misoriented.count, "misoriented edges");
    add(fans.nonmanifold.count, "non-manifold vertices");
    return extra.empty() ? extra : extra + ")";
}

}  // namespace

namespace {

// validate_mesh, keeping the corner table for a caller that wants the twins.
Status validate(const Mesh& mesh, const std::string& name, ManifoldReport* report,
                CornerTable& table) {
    PMC_TRY(check_elements(mesh, name, FaceRules::surface));
    table = build_corner_table(mesh);
    EdgeFindings edges;
    FanFindings fans;
    classify_edges_and_fans(mesh, table, edges, fans);

    ManifoldReport counts;
    counts.boundary_edges = edges.boundary_edges;
    counts.unused_vertices = fans.unused_vertices;
    counts.nonmanifold_edges = edges.nonmanifold.count;
    counts.misoriented_edges = edges.misoriented.count;
    counts.nonmanifold_vertices = fans.nonmanifold.count;
    if (report != nullptr)
        *report = counts;  // partial counts, even when the mesh is refused

    if (edges.nonmanifold.count > 0) {
        return make_error(ErrorCode::non_manifold,
                          prefixed(name, nonmanifold_edge_message(mesh, edges.nonmanifold) +
                                             also_found(edges, fans, false)));
    }
    if (edges.misoriented.count > 0) {
        return make_error(ErrorCode::non_manifold,
                          prefixed(name, misoriented_edge_message(mesh, edges.misoriented) +
                                             also_found(edges, fans, true)));
    }
    if (fans.nonmanifold.count > 0) {
        return make_error(ErrorCode::non_manifold,
                          prefixed(name, fans.nonmanifold.message("non-manifold vertices")));
    }
    // The statistics only matter to a caller that asked for them (the encoder does not).
    if (report != nullptr) {
        counts.boundary_loops = count_boundary_loops(mesh, table);
        counts.components = count_components(mesh, table);
        *report = counts;
    }
    return {};
}

}  // namespace

Status check_mesh_elements(const Mesh& mesh, const std::string& name) {
    PMC_TRY(check_elements(mesh, name, FaceRules::indices));
    PMC_TRY(check_lines_and_points(mesh, name));
    return codec::check_attributes(mesh, name);
}

Status validate_mesh(const Mesh& mesh, const std::string& name, ManifoldReport* report) {
    CornerTable table;
    return validate(mesh, name, report, table);
}

Status validate_mesh_with_twins(const Mesh& mesh, codec::LargeVector<std::uint32_t>& twins) {
    CornerTable table;
    PMC_TRY(validate(mesh, {}, nullptr, table));
    static_assert(k_no_twin == k_none);
    twins = std::move(table.twin);
    return {};
}

}  // namespace pmc

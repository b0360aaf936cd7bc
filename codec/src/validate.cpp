// The manifold validator (validate.hpp). It never builds a map per edge: corners (a face's
// directed edges, identified by their position in face_indices) are bucketed by their origin
// vertex with a counting sort and each bucket is sorted by target, so finding the twin of
// u -> w is a binary search in w's bucket. Everything is O(corners log valence) time and
// O(corners) memory, deterministic, and independent of the order vertices are numbered in.
//
// Order of checks: element rules first (invalid_mesh: offsets, indices, degree, repeated
// vertices, coordinates), then edges (non_manifold: three or more faces on an edge, then two
// faces using it in the same direction), then vertex fans (non_manifold). Each message names
// the first offender (the one met first in face order, or the lowest vertex) and counts the
// rest of its kind.

#include "pmc/codec/validate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

void check_faces(const Mesh& mesh, ElementFindings& findings) {
    const std::size_t vertex_count = mesh.vertex_count();
    // seen[v] == f + 1 while face f is being checked: a repeat costs O(1) to find.
    Array<std::uint32_t> seen(vertex_count, 0);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        if (face.size() < 3) {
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
            if (seen[v] == stamp && !repeated) {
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

Status check_elements(const Mesh& mesh, const std::string& name) {
    PMC_TRY(check_offsets(mesh, name));
    if (mesh.vertex_count() > k_none) {
        return make_error(ErrorCode::invalid_mesh,
                          prefixed(name, "more vertices than 32-bit indices can name"));
    }
    ElementFindings findings;
    check_faces(mesh, findings);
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

struct OutCorner {
    std::uint32_t target;
    std::uint32_t corner;  // position in face_indices; its origin is face_indices[corner]
};

// The mesh's corners seen from their origin vertex. Corner c runs from face_indices[c] to
// face_indices[next[c]]; out[out_start[v] .. out_start[v + 1]) are v's corners by target.
struct CornerTable {
    static constexpr std::ptrdiff_t k_scan_bucket = 16;  // buckets up to this size are scanned

    Array<std::uint32_t> next;
    Array<std::uint32_t> out_start;
    Array<OutCorner> out;
    Array<std::uint32_t> twin;  // the one opposite corner of a manifold edge, or k_none

    std::uint32_t origin(const Mesh& mesh, std::uint32_t c) const { return mesh.face_indices[c]; }
    std::uint32_t target(const Mesh& mesh, std::uint32_t c) const {
        return mesh.face_indices[next[c]];
    }
    // The run of v's corners that end at w. A bucket holds a vertex's valence or so: a
    // forward scan there beats a binary search, whose branches the data decide.
    std::pair<std::uint32_t, std::uint32_t> run(std::uint32_t v, std::uint32_t w) const {
        const auto begin = out.begin() + out_start[v];
        const auto end = out.begin() + out_start[v + 1];
        auto lo = begin;
        if (end - begin <= k_scan_bucket) {
            while (lo != end && lo->target < w)
                ++lo;
        } else {
            lo = std::lower_bound(begin, end, w,
                                  [](const OutCorner& o, std::uint32_t t) { return o.target < t; });
        }
        auto hi = lo;
        while (hi != end && hi->target == w)
            ++hi;
        return {static_cast<std::uint32_t>(lo - out.begin()),
                static_cast<std::uint32_t>(hi - out.begin())};
    }
};

CornerTable build_corner_table(const Mesh& mesh) {
    const std::size_t corner_count = mesh.face_indices.size();
    CornerTable table;
    table.next.assign(corner_count, 0);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const std::uint32_t begin = mesh.face_offsets[f];
        const std::uint32_t end = mesh.face_offsets[f + 1];
        for (std::uint32_t c = begin; c < end; ++c)
            table.next[c] = c + 1 == end ? begin : c + 1;
    }
    table.out_start.assign(mesh.vertex_count() + 1, 0);
    for (const std::uint32_t v : mesh.face_indices)
        ++table.out_start[v + 1];
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        table.out_start[v + 1] += table.out_start[v];
    }
    table.out.assign(corner_count, OutCorner{});
    Array<std::uint32_t> fill(table.out_start.begin(), table.out_start.end() - 1);
    for (std::uint32_t c = 0; c < corner_count; ++c) {
        table.out[fill[mesh.face_indices[c]]++] = {table.target(mesh, c), c};
    }
    const auto before = [](const OutCorner& a, const OutCorner& b) {
        return a.target != b.target ? a.target < b.target : a.corner < b.corner;
    };
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const auto begin = table.out.begin() + table.out_start[v];
        const auto end = table.out.begin() + table.out_start[v + 1];
        if (end - begin > CornerTable::k_scan_bucket) {
            std::sort(begin, end, before);
            continue;
        }
        // Insertion sort: a bucket holds a vertex's valence or so, where std::sort's set-up
        // costs more than the sorting.
        for (auto i = begin + (begin != end); i < end; ++i) {
            const OutCorner x = *i;
            auto j = i;
            for (; j != begin && before(x, *(j - 1)); --j)
                *j = *(j - 1);
            *j = x;
        }
    }
    table.twin.assign(corner_count, k_none);
    return table;
}

std::uint32_t face_of(const Mesh& mesh, std::uint32_t corner) {
    const auto it = std::upper_bound(mesh.face_offsets.begin(), mesh.face_offsets.end(), corner);
    return static_cast<std::uint32_t>(it - mesh.face_offsets.begin() - 1);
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

// Classifies every undirected edge once and links the twins of manifold edges.
EdgeFindings classify_edges(const Mesh& mesh, CornerTable& table) {
    EdgeFindings findings;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        std::uint32_t i = table.out_start[v];
        const std::uint32_t end = table.out_start[v + 1];
        while (i < end) {
            const std::uint32_t w = table.out[i].target;
            std::uint32_t j = i;
            while (j < end && table.out[j].target == w)
                ++j;
            const auto [ti, tj] = table.run(w, v);
            const std::uint32_t forward = j - i;
            const std::uint32_t backward = tj - ti;
            // Edge {v, w} is handled from its smaller end, or from v when w has no corner to v.
            if (v < w || backward == 0) {
                std::uint32_t first = table.out[i].corner;  // runs are sorted by corner
                if (backward > 0)
                    first = std::min(first, table.out[ti].corner);
                const std::uint32_t uses = forward + backward;
                if (uses >= 3) {
                    findings.nonmanifold.add(first, uses, k_none);
                } else if (uses == 2 && forward != 1) {
                    const std::uint32_t a = forward == 2 ? i : ti;
                    findings.misoriented.add(table.out[a].corner, 2, table.out[a + 1].corner);
                } else if (uses == 1) {
                    ++findings.boundary_edges;
                } else {
                    table.twin[table.out[i].corner] = table.out[ti].corner;
                    table.twin[table.out[ti].corner] = table.out[i].corner;
                }
            }
            i = j;
        }
    }
    return findings;
}

std::string edge_words(const Mesh& mesh, const CornerTable& table, std::uint32_t corner) {
    return "edge (" + std::to_string(table.origin(mesh, corner)) + ", " +
           std::to_string(table.target(mesh, corner)) + ")";
}

std::string nonmanifold_edge_message(const Mesh& mesh, const CornerTable& table,
                                     const EdgeOffense& offense) {
    return edge_words(mesh, table, offense.corner) + " is used by " + std::to_string(offense.uses) +
           " faces" + and_more(offense.count, "non-manifold edges");
}

std::string misoriented_edge_message(const Mesh& mesh, const CornerTable& table,
                                     const EdgeOffense& offense) {
    return edge_words(mesh, table, offense.corner) + " is used in the same direction by faces " +
           std::to_string(face_of(mesh, offense.corner)) + " and " +
           std::to_string(face_of(mesh, offense.other_corner)) + " (inconsistent orientation)" +
           and_more(offense.count, "misoriented edges");
}

// --- vertex fans ------------------------------------------------------------------------------

struct FanFindings {
    Tally nonmanifold;
    std::uint64_t unused_vertices = 0;
};

// Around vertex v, corner c (v -> w) is followed by next[twin[c]] (v -> x, the next face
// across edge {v, w}). That map is injective, so v's corners form chains and cycles; v is
// manifold when they form exactly one: one chain (a boundary vertex) or one cycle.
FanFindings count_fans(const Mesh& mesh, const CornerTable& table) {
    FanFindings findings;
    const std::size_t corner_count = mesh.face_indices.size();
    constexpr std::uint8_t k_has_predecessor = 1;
    constexpr std::uint8_t k_visited = 2;
    Array<std::uint8_t> flags(corner_count, 0);
    auto successor = [&](std::uint32_t c) {
        const std::uint32_t t = table.twin[c];
        return t == k_none ? k_none : table.next[t];
    };
    // s (v -> x) is the successor of some corner exactly when the corner before it in its
    // face (w -> v) has a twin (v -> w, whose successor is then s): one pass in memory order.
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const std::uint32_t begin = mesh.face_offsets[f];
        const std::uint32_t end = mesh.face_offsets[f + 1];
        for (std::uint32_t s = begin, before = end - 1; s < end; before = s++) {
            if (table.twin[before] != k_none)
                flags[s] |= k_has_predecessor;
        }
    }
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
        const std::uint32_t begin = table.out_start[v];
        const std::uint32_t end = table.out_start[v + 1];
        if (begin == end) {
            ++findings.unused_vertices;
            continue;
        }
        std::uint64_t fans = 0;
        auto walk = [&](std::uint32_t c) {
            ++fans;
            for (; c != k_none && !(flags[c] & k_visited); c = successor(c))
                flags[c] |= k_visited;
        };
        for (std::uint32_t i = begin; i < end; ++i) {  // chains, from their first corner
            const std::uint32_t c = table.out[i].corner;
            if (!(flags[c] & k_has_predecessor))
                walk(c);
        }
        for (std::uint32_t i = begin; i < end; ++i) {  // what is left lies on cycles
            const std::uint32_t c = table.out[i].corner;
            if (!(flags[c] & k_visited))
                walk(c);
        }
        if (fans > 1) {
            findings.nonmanifold.add([&] {
                return "vertex " + std::to_string(v) + " joins " + std::to_string(fans) +
                       " separate fans of faces (a non-manifold \"bow-tie\" vertex)";
            });
        }
    }
    return findings;
}

// --- statistics of a valid mesh ---------------------------------------------------------------

// On a manifold mesh every boundary vertex has exactly one outgoing boundary corner, so
// "origin -> target of the boundary corner" is a permutation of the boundary vertices whose
// cycles are the boundary loops.
std::uint64_t count_boundary_loops(const Mesh& mesh, const CornerTable& table) {
    Array<std::uint32_t> boundary_next(mesh.vertex_count(), k_none);
    for (std::uint32_t c = 0; c < mesh.face_indices.size(); ++c) {
        // Only called on manifold meshes, where a corner without a twin is a boundary edge.
        if (table.twin[c] == k_none)
            boundary_next[table.origin(mesh, c)] = table.target(mesh, c);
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
    PMC_TRY(check_elements(mesh, name));
    table = build_corner_table(mesh);
    const EdgeFindings edges = classify_edges(mesh, table);
    const FanFindings fans = count_fans(mesh, table);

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
                          prefixed(name, nonmanifold_edge_message(mesh, table, edges.nonmanifold) +
                                             also_found(edges, fans, false)));
    }
    if (edges.misoriented.count > 0) {
        return make_error(ErrorCode::non_manifold,
                          prefixed(name, misoriented_edge_message(mesh, table, edges.misoriented) +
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

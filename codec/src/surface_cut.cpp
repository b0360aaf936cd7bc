#include "surface_cut.hpp"

#include "face_cycles.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <span>
#include <utility>

namespace pmc::codec {
namespace {

constexpr std::uint32_t k_none = std::numeric_limits<std::uint32_t>::max();

// The surface's corners: corner c runs from vertex[c] to vertex[next[c]] in face face_of[c].
struct Corners {
    std::vector<std::uint32_t> vertex;  // input vertex at first, then surface vertex
    std::vector<std::uint32_t> next;
    std::vector<std::uint32_t> face_of;
    std::vector<std::uint32_t> twin;  // the joined corner of the other face, or k_none
};

bool is_surface_face(std::span<const std::uint32_t> face, std::vector<std::uint32_t>& seen,
                     std::uint32_t stamp) {
    if (face.size() < 3)
        return false;
    for (const std::uint32_t v : face) {
        if (seen[v] == stamp)
            return false;
        seen[v] = stamp;
    }
    return true;
}

// The faces among `candidates` whose cycle (either way round, face_cycles.hpp) an earlier one
// already has, each with the first that has it: a face given twice (a two-sided sheet's back,
// an exporter's repeat) is restored from that first one rather than cutting every edge around
// it.
std::vector<std::pair<std::uint32_t, std::uint32_t>> repeated_faces(
    const Mesh& input, std::vector<std::uint32_t> candidates) {
    sort_by_cycle(input, candidates);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> repeats;
    std::uint32_t first = 0;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        const std::uint32_t f = candidates[i];
        if (i > 0 && compare_cycles(input.face(f), unoriented_reading(input.face(f)),
                                    input.face(first), unoriented_reading(input.face(first))) == 0)
            repeats.emplace_back(f, first);  // equal readings come by face: first is lowest
        else
            first = f;
    }
    return repeats;
}

// An edge use: the corner, keyed by its undirected edge.
struct EdgeUse {
    std::uint64_t key;  // lower vertex << 32 | higher vertex
    std::uint32_t corner;
    bool operator<(const EdgeUse& o) const {
        return key != o.key ? key < o.key : corner < o.corner;
    }
};

std::vector<EdgeUse> sorted_uses(const Corners& c) {
    std::vector<EdgeUse> uses(c.vertex.size());
    for (std::uint32_t i = 0; i < uses.size(); ++i) {
        const std::uint64_t a = c.vertex[i], b = c.vertex[c.next[i]];
        uses[i] = {a < b ? (a << 32 | b) : (b << 32 | a), i};
    }
    std::sort(uses.begin(), uses.end());
    return uses;
}

bool forward(const Corners& c, std::uint32_t corner) {
    return c.vertex[corner] < c.vertex[c.next[corner]];
}

// Calls visit(first, count) for each run of uses of one edge.
template <typename Visit>
void for_each_edge(const std::vector<EdgeUse>& uses, Visit visit) {
    for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i + 1;
        while (j < uses.size() && uses[j].key == uses[i].key)
            ++j;
        visit(i, j - i);
        i = j;
    }
}

// Joins the two faces of every edge that exactly two faces use in opposite directions; counts
// the other edges of two or more faces as cut.
std::uint64_t join_manifold_edges(Corners& c) {
    const std::vector<EdgeUse> uses = sorted_uses(c);
    std::uint64_t cut = 0;
    for_each_edge(uses, [&](std::size_t first, std::size_t count) {
        if (count == 1)
            return;
        const std::uint32_t a = uses[first].corner, b = uses[first + 1].corner;
        if (count == 2 && forward(c, a) != forward(c, b)) {
            c.twin[a] = b;
            c.twin[b] = a;
        } else {
            ++cut;
        }
    });
    return cut;
}

// Orients the faces consistently where their edges allow (Gueziec et al.'s orientation step):
// faces meeting on an edge that exactly two faces use are given opposite directions along it,
// breadth first from each component's lowest face; an edge that a cycle of such constraints
// contradicts (a Mobius strip) is left for the cut. Each component then flips whichever side
// is smaller. Returns the faces flipped, ascending; `c.vertex` and `surface` are updated.
std::vector<std::uint32_t> orient_faces(Corners& c, Mesh& surface,
                                        std::vector<std::uint32_t>& surface_corners) {
    const std::vector<EdgeUse> uses = sorted_uses(c);
    const std::size_t faces = surface.face_count();
    // Per face, its neighbours through two-use edges and whether they run the same way.
    std::vector<std::uint32_t> start(faces + 1, 0);
    std::vector<std::pair<std::uint32_t, std::uint8_t>> links;
    std::vector<std::array<std::uint32_t, 3>> pairs;  // face, face, same direction
    for_each_edge(uses, [&](std::size_t first, std::size_t count) {
        if (count != 2)
            return;
        const std::uint32_t a = uses[first].corner, b = uses[first + 1].corner;
        const std::uint32_t same = forward(c, a) == forward(c, b) ? 1 : 0;
        pairs.push_back({c.face_of[a], c.face_of[b], same});
    });
    for (const auto& p : pairs) {
        ++start[p[0] + 1];
        ++start[p[1] + 1];
    }
    for (std::size_t f = 0; f < faces; ++f)
        start[f + 1] += start[f];
    links.resize(start[faces]);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& p : pairs) {
        links[fill[p[0]]++] = {p[1], static_cast<std::uint8_t>(p[2])};
        links[fill[p[1]]++] = {p[0], static_cast<std::uint8_t>(p[2])};
    }
    constexpr std::uint8_t k_unseen = 2;
    std::vector<std::uint8_t> flip(faces, k_unseen);
    std::vector<std::uint32_t> component;
    for (std::uint32_t root = 0; root < faces; ++root) {
        if (flip[root] != k_unseen)
            continue;
        component.assign(1, root);
        flip[root] = 0;
        std::size_t flipped = 0;
        for (std::size_t at = 0; at < component.size(); ++at) {
            const std::uint32_t f = component[at];
            for (std::uint32_t l = start[f]; l < start[f + 1]; ++l) {
                const auto [g, same] = links[l];
                if (flip[g] != k_unseen)
                    continue;
                flip[g] = static_cast<std::uint8_t>(flip[f] ^ same);
                flipped += flip[g];
                component.push_back(g);
            }
        }
        if (2 * flipped > component.size()) {
            for (const std::uint32_t f : component)
                flip[f] ^= 1;
        }
    }
    std::vector<std::uint32_t> flipped_faces;
    for (std::uint32_t f = 0; f < faces; ++f) {
        if (flip[f] != 1)
            continue;
        flipped_faces.push_back(f);
        auto begin = surface.face_indices.begin() + surface.face_offsets[f];
        std::reverse(begin, surface.face_indices.begin() + surface.face_offsets[f + 1]);
        std::reverse(surface_corners.begin() + surface.face_offsets[f],
                     surface_corners.begin() + surface.face_offsets[f + 1]);
    }
    c.vertex = surface.face_indices;
    return flipped_faces;
}

// Separates the joined corners whose faces disagree on a key at either end of their edge;
// returns how many edges that cut.
std::uint64_t cut_seams(Corners& c, std::span<const std::uint32_t> surface_corners,
                        std::span<const std::uint32_t> corner_keys) {
    std::uint64_t seams = 0;
    auto key = [&](std::uint32_t corner) { return corner_keys[surface_corners[corner]]; };
    for (std::uint32_t a = 0; a < c.twin.size(); ++a) {
        const std::uint32_t b = c.twin[a];
        if (b == k_none || b < a)
            continue;
        // a runs u -> v, b runs v -> u: u is at a and next(b), v at next(a) and b.
        if (key(a) != key(c.next[b]) || key(c.next[a]) != key(b)) {
            c.twin[a] = k_none;
            c.twin[b] = k_none;
            ++seams;
        }
    }
    return seams;
}

std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

// Gives every corner the surface vertex of its fan: corners at one input vertex joined through
// an edge are one fan. Returns copy_of for the copies.
std::vector<std::uint32_t> number_fans(Corners& c, const std::vector<std::uint32_t>& input_vertex,
                                       std::uint32_t input_vertices) {
    const auto corners = static_cast<std::uint32_t>(c.vertex.size());
    std::vector<std::uint32_t> parent(corners);
    for (std::uint32_t i = 0; i < corners; ++i)
        parent[i] = i;
    auto unite = [&](std::uint32_t x, std::uint32_t y) {
        x = find_root(parent, x);
        y = find_root(parent, y);
        if (x != y)
            parent[std::max(x, y)] = std::min(x, y);
    };
    for (std::uint32_t i = 0; i < corners; ++i) {
        const std::uint32_t t = c.twin[i];
        if (t != k_none && i < t) {  // i runs u -> v, t runs v -> u
            unite(i, c.next[t]);
            unite(c.next[i], t);
        }
    }
    std::vector<std::uint32_t> fan_vertex(corners, k_none);  // by root
    std::vector<std::uint8_t> taken(input_vertices, 0);
    std::vector<std::uint32_t> copy_of;
    for (std::uint32_t i = 0; i < corners; ++i) {
        const std::uint32_t root = find_root(parent, i);
        if (fan_vertex[root] == k_none) {
            const std::uint32_t v = input_vertex[i];
            if (!taken[v]) {
                taken[v] = 1;
                fan_vertex[root] = v;
            } else {
                fan_vertex[root] = input_vertices + static_cast<std::uint32_t>(copy_of.size());
                copy_of.push_back(v);
            }
        }
        c.vertex[i] = fan_vertex[root];
    }
    return copy_of;
}

void detach_face(Corners& c, const Mesh& surface, std::uint32_t face) {
    for (std::uint32_t i = surface.face_offsets[face]; i < surface.face_offsets[face + 1]; ++i) {
        if (c.twin[i] != k_none) {
            c.twin[c.twin[i]] = k_none;
            c.twin[i] = k_none;
        }
    }
}

// Detaches the faces beyond the first of every edge that the fans still leave non-manifold;
// returns how many.
std::uint64_t detach_nonmanifold_edges(Corners& c, const Mesh& surface,
                                       std::vector<std::uint8_t>& detached) {
    const std::vector<EdgeUse> uses = sorted_uses(c);
    std::uint64_t count_detached = 0;
    for_each_edge(uses, [&](std::size_t first, std::size_t count) {
        if (count == 1)
            return;
        if (count == 2 && forward(c, uses[first].corner) != forward(c, uses[first + 1].corner))
            return;
        for (std::size_t u = first + 1; u < first + count; ++u) {
            const std::uint32_t f = c.face_of[uses[u].corner];
            if (!detached[f]) {
                detached[f] = 1;
                ++count_detached;
                detach_face(c, surface, f);
            }
        }
    });
    return count_detached;
}

}  // namespace

SurfaceCut cut_surface(const Mesh& input, std::span<const std::uint32_t> corner_keys) {
    SurfaceCut out;
    const auto n = static_cast<std::uint32_t>(input.vertex_count());
    out.surface.positions = input.positions;
    std::vector<std::uint8_t> loose(input.face_count(), 0);
    std::vector<std::uint32_t> seen(n, 0);
    std::vector<std::uint32_t> candidates;
    for (std::uint32_t f = 0; f < input.face_count(); ++f) {
        if (is_surface_face(input.face(f), seen, f + 1))
            candidates.push_back(f);
        else
            loose[f] = 1;
    }
    std::vector<std::uint8_t> repeat(input.face_count(), 0);
    out.repeated_faces = repeated_faces(input, std::move(candidates));
    std::sort(out.repeated_faces.begin(), out.repeated_faces.end());
    for (const auto& [f, first] : out.repeated_faces)
        repeat[f] = 1;
    for (std::uint32_t f = 0; f < input.face_count(); ++f) {
        if (loose[f]) {
            out.loose_faces.push_back(f);
        } else if (!repeat[f]) {
            out.surface_faces.push_back(f);
            out.surface.add_face(input.face(f));
            for (std::uint32_t i = input.face_offsets[f]; i < input.face_offsets[f + 1]; ++i)
                out.surface_corners.push_back(i);
        }
    }
    Mesh& surface = out.surface;
    const std::size_t corners = surface.face_indices.size();
    Corners c;
    c.vertex = surface.face_indices;
    c.next.assign(corners, 0);
    c.face_of.assign(corners, 0);
    c.twin.assign(corners, k_none);
    for (std::uint32_t f = 0; f < surface.face_count(); ++f) {
        const std::uint32_t begin = surface.face_offsets[f], end = surface.face_offsets[f + 1];
        for (std::uint32_t i = begin; i < end; ++i) {
            c.next[i] = i + 1 < end ? i + 1 : begin;
            c.face_of[i] = f;
        }
    }
    out.flipped_faces = orient_faces(c, surface, out.surface_corners);
    const std::vector<std::uint32_t> input_vertex = c.vertex;
    out.cut_edges = join_manifold_edges(c);
    if (!corner_keys.empty()) {
        out.seam_edges = cut_seams(c, out.surface_corners, corner_keys);
        out.cut_edges += out.seam_edges;
    }
    std::vector<std::uint8_t> detached(surface.face_count(), 0);
    for (;;) {
        out.copy_of = number_fans(c, input_vertex, n);
        const std::uint64_t more = detach_nonmanifold_edges(c, surface, detached);
        if (more == 0)
            break;
        out.detached_faces += more;
    }
    surface.face_indices = std::move(c.vertex);
    for (const std::uint32_t v : out.copy_of)
        surface.positions.push_back(input.positions[v]);
    return out;
}

}  // namespace pmc::codec

#include "halfedge_mesh.hpp"

#include <algorithm>
#include <string>

namespace pmc::codec {

namespace {
constexpr std::size_t k_layout_prefetch = 16;  // faces ahead (build with a layout)
}  // namespace

Result<HalfedgeMesh> HalfedgeMesh::build(std::vector<IVec3> positions,
                                         std::span<const std::uint32_t> face_offsets,
                                         std::span<const std::uint32_t> face_indices,
                                         std::span<const std::uint8_t> hole_faces,
                                         std::span<const Index> corner_twins,
                                         const Layout* layout) {
    HalfedgeMesh m;
    const std::size_t nv = positions.size();
    const std::size_t nf = face_offsets.empty() ? 0 : face_offsets.size() - 1;
    const std::size_t nc = face_indices.size();
    // The input face of face id i, and (with a layout) the vertex id of every input vertex.
    auto input_face = [&](std::size_t i) -> std::size_t { return layout ? layout->faces[i] : i; };
    LargeVector<Index> vertex_id;
    Index next_vertex = 0;
    if (layout != nullptr) {
        if (layout->faces.size() != nf || layout->gates.size() != nf || corner_twins.size() != nc) {
            return make_error(ErrorCode::invalid_argument,
                              "build layout does not list every face once, or comes without "
                              "the corner twins");
        }
        vertex_id.assign(nv, k_none);
    }
    auto vid = [&](std::uint32_t v) -> Index { return layout ? vertex_id[v] : v; };
    m.m_vertex_he.assign(nv, k_none);
    m.m_live_vertices = nv;

    // Halfedge of each corner. A corner u->w pairs with the corner w->u if there is one;
    // otherwise its twin is a boundary halfedge, later linked into a hole face.
    LargeVector<Index> corner_he(nc, k_none);
    m.m_he.reserve(nc + nc / 8 + 16);  // one per corner, plus the boundary halfedges
    auto pair_corner = [&](std::size_t c, Index twin_corner, Index w, Index u) {
        const Index h = static_cast<Index>(m.m_he.size());
        m.m_he.push_back({vid(w), k_none, k_none, k_none});
        m.m_he.push_back({vid(u), k_none, k_none, k_none});
        corner_he[c] = h;
        if (twin_corner != k_none)
            corner_he[twin_corner] = h + 1;
    };
    auto corner_target = [&](std::size_t c, std::size_t f_begin, std::size_t f_end) {
        return face_indices[c + 1 < f_end ? c + 1 : f_begin];
    };
    // Face id i (input face f), once every corner of f has its halfedge.
    m.m_face_he.reserve(nf + 16);
    auto link_face = [&](std::size_t i, std::size_t f) {
        const bool hole = !hole_faces.empty() && hole_faces[f] != 0;
        const Index id = m.new_face(hole);
        const std::uint32_t b = face_offsets[f], e = face_offsets[f + 1];
        for (std::uint32_t c = b; c < e; ++c) {
            const Index h = corner_he[c];
            const Index hn = corner_he[c + 1 < e ? c + 1 : b];
            m.m_he[h].next = hn;
            m.m_he[hn].prev = h;
            m.m_he[h].face = id;
        }
        m.m_face_he[id] = corner_he[layout ? layout->gates[i] : b];
    };
    if (!corner_twins.empty()) {
        // The validator's pairing (corner_twins.hpp). One pass over the faces in id order
        // numbers each face's new vertices, pairs its corners and links it, while its
        // corners are in cache (with a layout that order is not the input's).
        for (std::size_t i = 0; i < nf; ++i) {
            if (layout != nullptr && i + k_layout_prefetch < nf) {
                // A layout visits the input's faces out of order; its gates say where a face's
                // corners lie before the face is reached, so their lines are fetched ahead.
                const Index f_ahead = layout->faces[i + k_layout_prefetch];
                const Index g_ahead = layout->gates[i + k_layout_prefetch];
                if (f_ahead < nf && g_ahead < nc) {
                    __builtin_prefetch(&face_offsets[f_ahead]);
                    __builtin_prefetch(&face_indices[g_ahead]);
                    __builtin_prefetch(&corner_twins[g_ahead]);
                    __builtin_prefetch(&corner_he[g_ahead], 1);
                }
            }
            const std::size_t f = input_face(i);
            if (f >= nf) {
                return make_error(ErrorCode::invalid_argument, "build layout names a bad face");
            }
            const std::uint32_t b = face_offsets[f], e = face_offsets[f + 1];
            if (layout != nullptr) {
                if (layout->gates[i] < b || layout->gates[i] >= e) {
                    return make_error(ErrorCode::invalid_argument,
                                      "build layout gives a face a gate of another");
                }
                for (std::uint32_t c = b; c < e; ++c) {
                    Index& id = vertex_id[face_indices[c]];
                    if (id == k_none)
                        id = next_vertex++;
                }
            }
            for (std::uint32_t c = b; c < e; ++c) {
                if (corner_he[c] == k_none)
                    pair_corner(c, corner_twins[c], corner_target(c, b, e), face_indices[c]);
            }
            // A face listed twice finds its corners paired already.
            if (m.m_he[corner_he[b]].face != k_none) {
                return make_error(ErrorCode::invalid_argument, "build layout lists a face twice");
            }
            link_face(i, f);
        }
    } else {
        // Corners grouped by their start vertex (counting sort), to find each corner's twin.
        LargeVector<Index> start(nv + 1, 0);
        for (std::uint32_t v : face_indices)
            ++start[v + 1];
        for (std::size_t v = 0; v < nv; ++v)
            start[v + 1] += start[v];
        LargeVector<Index> corner_to(nc), by_start(nc);
        {
            LargeVector<Index> fill(start.begin(), start.end() - 1);
            for (std::size_t f = 0; f < nf; ++f) {
                const std::uint32_t b = face_offsets[f], e = face_offsets[f + 1];
                for (std::uint32_t c = b; c < e; ++c) {
                    corner_to[c] = corner_target(c, b, e);
                    by_start[fill[face_indices[c]]++] = c;
                }
            }
        }
        for (std::size_t c = 0; c < nc; ++c) {
            if (corner_he[c] != k_none)
                continue;
            const Index u = face_indices[c], w = corner_to[c];
            Index twin_corner = k_none;
            for (Index k = start[w]; k < start[w + 1]; ++k) {
                if (corner_to[by_start[k]] == u) {
                    twin_corner = by_start[k];
                    break;
                }
            }
            if (twin_corner != k_none && corner_he[twin_corner] != k_none) {
                return make_error(ErrorCode::non_manifold, "edge (" + std::to_string(u) + ", " +
                                                               std::to_string(w) +
                                                               ") is used by more than two faces");
            }
            pair_corner(c, twin_corner, w, u);
        }
        for (std::size_t f = 0; f < nf; ++f)
            link_face(f, f);
    }
    const std::size_t nh = m.m_he.size();
    if (layout != nullptr) {
        // Unused vertices last, in input order; then the positions in the new order.
        for (Index& id : vertex_id) {
            if (id == k_none)
                id = next_vertex++;
        }
        m.m_positions.resize(nv);
        for (std::size_t v = 0; v < nv; ++v)
            m.m_positions[vertex_id[v]] = positions[v];
        if (layout->vertex_source != nullptr) {
            layout->vertex_source->resize(nv);
            for (std::size_t v = 0; v < nv; ++v)
                (*layout->vertex_source)[vertex_id[v]] = static_cast<Index>(v);
        }
    } else {
        m.m_positions.assign(positions.begin(), positions.end());
    }
    // Each vertex's halfedge is that of its last corner in input order, whatever the layout:
    // the decimation walks vertex rings from it (decimation.hpp), so the layout changes no
    // encoder decision.
    for (std::size_t c = 0; c < nc; ++c)
        m.m_vertex_he[vid(face_indices[c])] = corner_he[c];
    // Boundary halfedges: link each into a loop and give each loop a hole face.
    LargeVector<Index> hole_out(nv, k_none);
    for (Index h = 0; h < nh; ++h) {
        if (m.m_he[h].face != k_none)
            continue;
        const Index u = m.from(h);
        if (hole_out[u] != k_none) {
            return make_error(ErrorCode::non_manifold,
                              "vertex " + std::to_string(u) + " has several boundary fans");
        }
        hole_out[u] = h;
    }
    for (Index h = 0; h < nh; ++h) {
        if (m.m_he[h].face != k_none || m.m_he[h].next != k_none)
            continue;
        const Index id = m.new_face(true);
        m.m_face_he[id] = h;
        Index g = h;
        do {
            const Index gn = hole_out[m.to(g)];
            if (gn == k_none || (gn != h && m.m_he[gn].face != k_none) ||
                m.m_he[g].next != k_none) {
                return make_error(ErrorCode::non_manifold,
                                  "inconsistent boundary at vertex " + std::to_string(m.to(g)));
            }
            m.m_he[g].next = gn;
            m.m_he[gn].prev = g;
            m.m_he[g].face = id;
            g = gn;
        } while (g != h);
    }
    m.m_stamp.assign(nv, 0);
    return m;
}

bool HalfedgeMesh::is_boundary_vertex(Index v) const {
    const Index h0 = m_vertex_he[v];
    if (h0 == k_none)
        return false;
    Index h = h0;
    do {
        if (is_hole(m_he[h].face))
            return true;
        h = rotate(h);
    } while (h != h0);
    return false;
}

Index HalfedgeMesh::new_face(bool hole) {
    Index f;
    if (!m_free_faces.empty()) {
        f = m_free_faces.back();
        m_free_faces.pop_back();
        m_face_hole[f] = hole ? 1 : 0;
    } else {
        f = static_cast<Index>(m_face_he.size());
        m_face_he.push_back(k_none);
        m_face_hole.push_back(hole ? 1 : 0);
    }
    if (!hole)
        ++m_live_real_faces;
    return f;
}

void HalfedgeMesh::free_face(Index f) {
    if (!is_hole(f))
        --m_live_real_faces;
    m_face_he[f] = k_none;
    m_free_faces.push_back(f);
}

Index HalfedgeMesh::new_edge() {
    Index h;
    if (!m_free_edges.empty()) {
        h = m_free_edges.back();
        m_free_edges.pop_back();
    } else {
        h = static_cast<Index>(m_he.size());
        m_he.push_back({k_none, k_none, k_none, k_none});
        m_he.push_back({k_none, k_none, k_none, k_none});
    }
    return h;
}

void HalfedgeMesh::free_edge(Index h) {
    const Index e = h & ~1u;
    m_he[e].face = m_he[e + 1].face = k_none;
    m_free_edges.push_back(e);
}

Index HalfedgeMesh::split_corner(Index h_in) {
    const Index h_out = m_he[h_in].next;
    const Index before = m_he[h_in].prev;  // x -> a
    const Index after = m_he[h_out].next;  // b -> y
    const Index a = from(h_in), b = to(h_out);
    const Index f = m_he[h_in].face;
    const Index n0 = new_edge(), n1 = n0 + 1;  // n0: b -> a (triangle), n1: a -> b (rest)
    m_he[n0].to = a;
    m_he[n1].to = b;
    const Index t = new_face(false);
    // Triangle a -> v -> b -> a.
    m_he[h_out].next = n0;
    m_he[n0].prev = h_out;
    m_he[n0].next = h_in;
    m_he[h_in].prev = n0;
    m_he[h_in].face = m_he[h_out].face = m_he[n0].face = t;
    m_face_he[t] = h_in;
    // The rest keeps the face id: ... x -> a -> b -> y ...
    m_he[before].next = n1;
    m_he[n1].prev = before;
    m_he[n1].next = after;
    m_he[after].prev = n1;
    m_he[n1].face = f;
    m_face_he[f] = n1;
    return n0;
}

Index HalfedgeMesh::remove_vertex(Index v) {
    // Spokes v -> a_i counter-clockwise; face(spoke_i) is the triangle (v, a_i, a_i+1) whose
    // border halfedge next(spoke_i) = a_i -> a_i+1 becomes part of the merged polygon.
    thread_local std::vector<Index> spokes;
    spokes.clear();
    const Index h0 = m_vertex_he[v];
    Index h = h0;
    do {
        spokes.push_back(h);
        h = rotate(h);
    } while (h != h0);
    return remove_vertex(v, spokes);
}

Index HalfedgeMesh::finish_vertex_removal(Index v, Index merged, std::span<const Index> spokes) {
    m_face_he[merged] = m_he[spokes[0]].next;
    for (const Index spoke : spokes)
        free_edge(spoke);
    m_vertex_he[v] = k_none;
    --m_live_vertices;
    return merged;
}

Index HalfedgeMesh::remove_vertex(Index v, std::span<const Index> spokes) {
    const std::size_t d = spokes.size();
    const Index merged = m_he[spokes[0]].face;
    for (std::size_t i = 1; i < d; ++i)
        free_face(m_he[spokes[i]].face);
    for (std::size_t i = 0; i < d; ++i) {
        const Index g = m_he[spokes[i]].next;
        const Index gn = m_he[spokes[i + 1 == d ? 0 : i + 1]].next;
        m_he[g].next = gn;
        m_he[gn].prev = g;
        m_he[g].face = merged;
        const Index a = m_he[spokes[i]].to;
        if (m_vertex_he[a] == twin(spokes[i]))
            m_vertex_he[a] = g;
    }
    return finish_vertex_removal(v, merged, spokes);
}

Index HalfedgeMesh::remove_vertex_of_polygons(Index v, std::span<const Index> spokes) {
    // Face i is (v, a_i, ..., a_i+1): its path without v runs from next(spoke_i) to the
    // halfedge before prev(spoke_i) = a_i+1 -> v, and is followed by face i+1's path.
    const std::size_t d = spokes.size();
    const Index merged = m_he[spokes[0]].face;
    for (std::size_t i = 0; i < d; ++i) {
        const Index into_v = m_he[spokes[i]].prev;
        for (Index g = m_he[spokes[i]].next; g != into_v; g = m_he[g].next)
            m_he[g].face = merged;
    }
    for (std::size_t i = 1; i < d; ++i)
        free_face(m_he[spokes[i]].face);
    for (std::size_t i = 0; i < d; ++i) {
        const Index last = m_he[m_he[spokes[i]].prev].prev;
        const Index first_next = m_he[spokes[i + 1 == d ? 0 : i + 1]].next;
        const Index a = m_he[spokes[i]].to;
        if (m_vertex_he[a] == twin(spokes[i]))
            m_vertex_he[a] = m_he[spokes[i]].next;
        m_he[last].next = first_next;
        m_he[first_next].prev = last;
    }
    return finish_vertex_removal(v, merged, spokes);
}

// Face i of `faces` becomes face i; fails unless `faces` lists every live face exactly once.
bool HalfedgeMesh::number_faces(std::span<const Index> faces, Renumbering& map) const {
    if (faces.size() != live_faces())
        return false;
    map.face.assign(m_face_he.size(), k_none);
    for (std::size_t i = 0; i < faces.size(); ++i) {
        const Index f = faces[i];
        if (f >= m_face_he.size() || !face_alive(f) || map.face[f] != k_none)
            return false;
        map.face[f] = static_cast<Index>(i);
    }
    return true;
}

void HalfedgeMesh::start_numbering(Renumbering& map) const {
    map.halfedge.assign(m_he.size(), k_none);
    map.vertex.assign(m_positions.size(), k_none);
    map.next_pair = 0;
    map.next_vertex = 0;
}

bool HalfedgeMesh::compact_numbered(std::span<const Index> faces, std::span<const Index> isolated,
                                    Renumbering& map) {
    if (map.halfedge.size() != m_he.size() || map.vertex.size() != m_positions.size() ||
        map.next_pair != m_he.size() - 2 * m_free_edges.size()) {
        return false;
    }
    return number_faces(faces, map) && apply_renumbering(faces, isolated, map);
}

// Builds the renumbered arrays from the maps (number_faces() made map.face; the isolated
// vertices are numbered last here) and swaps them in. Fails, changing nothing, when the numbering
// misses a live edge or vertex or numbers a dead one.
bool HalfedgeMesh::apply_renumbering(std::span<const Index> faces, std::span<const Index> isolated,
                                     Renumbering& map) {
    Index next_vertex = map.next_vertex;
    for (const Index v : isolated) {
        if (v >= m_positions.size() || m_vertex_he[v] != k_none || map.vertex[v] != k_none)
            return false;
        map.vertex[v] = next_vertex++;
    }
    const Index next_pair = map.next_pair;
    // The spares keep the current capacity: the decoder grows its mesh after compacting.
    m_spare_he.reserve(m_he.capacity());
    m_spare_he.resize(next_pair);
    for (Index h = 0; h < m_he.size(); ++h) {
        const Index n = map.halfedge[h];
        const Halfedge& old = m_he[h];
        if ((n == k_none) != (old.face == k_none))
            return false;
        if (n == k_none)
            continue;
        m_spare_he[n] = {map.vertex[old.to], map.halfedge[old.next], map.halfedge[old.prev],
                         map.face[old.face]};
    }
    m_spare_face_he.reserve(m_face_he.capacity());
    m_spare_face_hole.reserve(m_face_hole.capacity());
    m_spare_face_he.resize(faces.size());
    m_spare_face_hole.resize(faces.size());
    for (std::size_t i = 0; i < faces.size(); ++i) {
        m_spare_face_he[i] = map.halfedge[m_face_he[faces[i]]];
        m_spare_face_hole[i] = m_face_hole[faces[i]];
    }
    m_spare_positions.reserve(m_positions.capacity());
    m_spare_vertex_he.reserve(m_vertex_he.capacity());
    m_spare_positions.resize(next_vertex);
    m_spare_vertex_he.resize(next_vertex);
    for (Index v = 0; v < m_positions.size(); ++v) {
        const Index n = map.vertex[v];
        if (n == k_none) {
            if (m_vertex_he[v] != k_none)
                return false;
            continue;
        }
        m_spare_positions[n] = m_positions[v];
        m_spare_vertex_he[n] = m_vertex_he[v] == k_none ? k_none : map.halfedge[m_vertex_he[v]];
    }
    m_he.swap(m_spare_he);
    m_face_he.swap(m_spare_face_he);
    m_face_hole.swap(m_spare_face_hole);
    m_positions.swap(m_spare_positions);
    m_vertex_he.swap(m_spare_vertex_he);
    m_stamp.resize(next_vertex);
    std::fill(m_stamp.begin(), m_stamp.end(), 0);
    m_stamp_value = 0;
    m_free_faces.clear();
    m_free_edges.clear();
    return true;
}

void HalfedgeMesh::reserve(std::size_t vertices, std::size_t faces, std::size_t halfedges) {
    m_positions.reserve(vertices);
    m_vertex_he.reserve(vertices);
    m_stamp.reserve(vertices);
    m_face_he.reserve(faces);
    m_face_hole.reserve(faces);
    m_he.reserve(halfedges);
}

Index HalfedgeMesh::add_isolated_vertex(const IVec3& p) {
    m_positions.push_back(p);
    m_vertex_he.push_back(k_none);
    m_stamp.push_back(0);
    ++m_live_vertices;
    return static_cast<Index>(m_positions.size() - 1);
}

Index HalfedgeMesh::insert_vertex(Index f, const IVec3& p) {
    const Index v = add_isolated_vertex(p);
    thread_local std::vector<Index> border, spokes;
    border.clear();
    spokes.clear();
    const Index g0 = m_face_he[f];
    Index g = g0;
    do {
        border.push_back(g);
        g = m_he[g].next;
    } while (g != g0);
    const std::size_t d = border.size();
    for (std::size_t i = 0; i < d; ++i) {
        const Index s = new_edge();  // s: v -> a_i, s+1: a_i -> v
        m_he[s].to = from(border[i]);
        m_he[s + 1].to = v;
        spokes.push_back(s);
    }
    for (std::size_t i = 0; i < d; ++i) {
        // Triangle a_i -> a_i+1 -> v -> a_i.
        const Index gi = border[i];
        const Index in = spokes[(i + 1) % d] + 1;  // a_i+1 -> v
        const Index out = spokes[i];               // v -> a_i
        const Index t = i == 0 ? f : new_face(false);
        m_he[gi].next = in;
        m_he[in].prev = gi;
        m_he[in].next = out;
        m_he[out].prev = in;
        m_he[out].next = gi;
        m_he[gi].prev = out;
        m_he[gi].face = m_he[in].face = m_he[out].face = t;
        m_face_he[t] = gi;
    }
    m_vertex_he[v] = spokes[0];
    return v;
}

bool HalfedgeMesh::can_remove_edge(Index h) {
    const Index t = twin(h);
    const Index fa = m_he[h].face, fb = m_he[t].face;
    if (fa == fb || is_hole(fa) || is_hole(fb))
        return false;
    if (++m_stamp_value == 0) {
        std::fill(m_stamp.begin(), m_stamp.end(), 0);
        m_stamp_value = 1;
    }
    for (Index g = m_he[h].next; g != h; g = m_he[g].next)
        m_stamp[m_he[g].to] = m_stamp_value;
    // Vertices of the other face, except the edge's two endpoints, must be new.
    for (Index g = m_he[t].next; m_he[g].next != t; g = m_he[g].next) {
        if (m_stamp[m_he[g].to] == m_stamp_value)
            return false;
    }
    return true;
}

void HalfedgeMesh::remove_edge(Index h) {
    const Index t = twin(h);
    const Index fa = m_he[h].face, fb = m_he[t].face;
    const Index ph = m_he[h].prev, nh = m_he[h].next, pt = m_he[t].prev, nt = m_he[t].next;
    const Index u = from(h), w = to(h);
    m_he[ph].next = nt;
    m_he[nt].prev = ph;
    m_he[pt].next = nh;
    m_he[nh].prev = pt;
    for (Index g = nt;; g = m_he[g].next) {
        m_he[g].face = fa;
        if (g == pt)
            break;
    }
    m_face_he[fa] = nh;
    if (m_vertex_he[u] == h)
        m_vertex_he[u] = nt;
    if (m_vertex_he[w] == t)
        m_vertex_he[w] = nh;
    free_face(fb);
    free_edge(h);
}

Mesh HalfedgeMesh::to_mesh(std::span<const Vec3d> vertex_positions,
                           std::span<const Index> rename) const {
    Mesh mesh;
    to_mesh(vertex_positions, mesh, rename);
    return mesh;
}

void HalfedgeMesh::to_mesh(std::span<const Vec3d> vertex_positions, Mesh& mesh,
                           std::span<const Index> rename) const {
    mesh.positions.assign(vertex_positions.begin(), vertex_positions.end());
    mesh.face_offsets.assign(1, 0);
    mesh.face_indices.clear();
    mesh.face_offsets.reserve(m_live_real_faces + 1);
    mesh.face_indices.reserve(m_he.size() / 2);
    for (Index f = 0; f < face_slots(); ++f) {
        if (!face_alive(f) || is_hole(f))
            continue;
        const Index h0 = m_face_he[f];
        Index h = h0;
        do {
            mesh.face_indices.push_back(rename.empty() ? from(h) : rename[from(h)]);
            h = m_he[h].next;
        } while (h != h0);
        mesh.face_offsets.push_back(static_cast<std::uint32_t>(mesh.face_indices.size()));
    }
}

}  // namespace pmc::codec

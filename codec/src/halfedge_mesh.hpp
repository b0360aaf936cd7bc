#pragma once
// The working mesh of the encoder and the decoder: a compact halfedge structure over integer
// (quantized) positions, with exactly the four local operations the codec needs. Boundaries
// are closed with "hole" faces (one per boundary loop), so the structure is always a closed
// 2-manifold; hole faces never change and are dropped on output.
//
// Halfedges come in pairs: twin(h) == h ^ 1, and edge e owns halfedges 2e and 2e+1. Around a
// vertex, rotate(h) = twin(prev(h)) steps to the next outgoing halfedge counter-clockwise.
// Elements are recycled through free lists; every traversal that affects the stream depends
// only on the combinatorics (next/twin), never on element ids or memory order.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "large_array.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::codec {

using Index = std::uint32_t;
inline constexpr Index k_none = UINT32_MAX;
using IVec3 = std::array<std::int32_t, 3>;

class HalfedgeMesh {
  public:
    // Builds from polygon faces (indices < positions.size()) that form a valid 2-manifold
    // (check with validate_mesh first). Boundary loops become hole faces, created in the
    // order of their first boundary halfedge. `hole_faces`, if not empty, flags input faces
    // that are holes already (the decoder's base mesh). `corner_twins`, if not empty, is the
    // pairing validate_mesh_with_twins() found (corner_twins.hpp), used instead of pairing the
    // corners again.
    //
    // Ids: without a layout, face i is input face i, vertex v input vertex v, and a face's
    // halfedge is that of its first corner. A layout (with corner_twins) lays the mesh out in
    // another face order: face i is input face faces[i], its halfedge that of corner gates[i]
    // (one of its own), halfedges are numbered face by face in that order, vertices in the
    // order the faces first use them (unused ones last, in input order), and vertex_source
    // (if given) receives the input id of every vertex. Either way a vertex's halfedge is that
    // of its last corner in input order, and hole faces come after the input's faces.
    struct Layout {
        std::span<const Index> faces;
        std::span<const Index> gates;
        LargeVector<Index>* vertex_source = nullptr;
    };
    static Result<HalfedgeMesh> build(std::vector<IVec3> positions,
                                      std::span<const std::uint32_t> face_offsets,
                                      std::span<const std::uint32_t> face_indices,
                                      std::span<const std::uint8_t> hole_faces = {},
                                      std::span<const Index> corner_twins = {},
                                      const Layout* layout = nullptr);

    // --- navigation --------------------------------------------------------------------
    Index twin(Index h) const { return h ^ 1u; }
    Index to(Index h) const { return m_he[h].to; }
    Index from(Index h) const { return m_he[h ^ 1u].to; }
    Index next(Index h) const { return m_he[h].next; }
    Index prev(Index h) const { return m_he[h].prev; }
    Index face(Index h) const { return m_he[h].face; }
    Index rotate(Index h) const { return twin(m_he[h].prev); }
    Index face_halfedge(Index f) const { return m_face_he[f]; }
    Index vertex_halfedge(Index v) const { return m_vertex_he[v]; }  // k_none: isolated
    bool is_hole(Index f) const { return m_face_hole[f] != 0; }

    const IVec3& position(Index v) const { return m_positions[v]; }
    IVec3& position(Index v) { return m_positions[v]; }

    Index vertex_slots() const { return static_cast<Index>(m_positions.size()); }
    Index face_slots() const { return static_cast<Index>(m_face_he.size()); }
    Index halfedge_slots() const { return static_cast<Index>(m_he.size()); }
    bool face_alive(Index f) const { return m_face_he[f] != k_none; }
    bool edge_alive(Index h) const { return m_he[h].face != k_none; }

    std::uint64_t live_vertices() const { return m_live_vertices; }
    std::uint64_t live_real_faces() const { return m_live_real_faces; }

    std::uint32_t face_degree(Index f) const {
        std::uint32_t d = 0;
        const Index h0 = m_face_he[f];
        Index h = h0;
        do {
            ++d;
            h = m_he[h].next;
        } while (h != h0);
        return d;
    }
    std::uint32_t vertex_valence(Index v) const {  // 0 for an isolated vertex
        const Index h0 = m_vertex_he[v];
        if (h0 == k_none)
            return 0;
        std::uint32_t d = 0;
        Index h = h0;
        do {
            ++d;
            h = rotate(h);
        } while (h != h0);
        return d;
    }
    bool is_boundary_vertex(Index v) const;  // incident to a hole face

    // --- the codec's operations ----------------------------------------------------------
    // Re-edging (encoder): in face(h_in), where h_in = a->v and next(h_in) = v->b, inserts the
    // edge a-b, cutting off the triangle (a, v, b). Returns the new halfedge b->a (in the
    // triangle); its twin a->b lies in the rest of the face, which keeps the face id.
    Index split_corner(Index h_in);
    // Vertex removal (encoder): every face around v must be a triangle. Merges them into one
    // polygon over v's neighbours and returns it. v becomes isolated (removed).
    Index remove_vertex(Index v);
    // The same given v's outgoing halfedges in rotate() order from vertex_halfedge(v), which
    // the caller has already walked (re-edging does not change them).
    Index remove_vertex(Index v, std::span<const Index> spokes);
    // The same when the faces around v may be any polygons (a chord vertex, decimation.hpp):
    // each face's path from one spoke's end to the next joins the merged polygon. Work: O(sum
    // of the faces' degrees).
    Index remove_vertex_of_polygons(Index v, std::span<const Index> spokes);
    // Vertex insertion (decoder): adds a vertex at `p` inside face f, joined to all of f's
    // vertices (a fan of triangles). Returns the new vertex.
    Index insert_vertex(Index f, const IVec3& p);
    // Edge removal (decoder): merges the two faces of h's edge into face(h). The caller has
    // checked can_remove_edge().
    void remove_edge(Index h);
    // The merge would keep the mesh valid: two different non-hole faces whose union repeats
    // no vertex. O(degree of both faces).
    bool can_remove_edge(Index h);

    // Real (non-hole) faces in id order, vertex v written as rename[v] (or v when rename is
    // empty); vertex_positions must already be in that numbering.
    Mesh to_mesh(std::span<const Vec3d> vertex_positions, std::span<const Index> rename = {}) const;
    // The same into `out`, whose buffers are reused.
    void to_mesh(std::span<const Vec3d> vertex_positions, Mesh& out,
                 std::span<const Index> rename = {}) const;

    Index add_isolated_vertex(const IVec3& p);

    // Renumbers the mesh for locality (both sides, between LODs), in three parts, so that a
    // pass that walks every face anyway (the chunk's face conquest) numbers each face while
    // its records are in cache: start_numbering(), then number_face() on each face of `faces`
    // in order, from any of its halfedges, then compact_numbered(faces, ...) with no change to
    // the mesh in between. Faces take the order given, which must list every live face once
    // (the conquest order); edges and vertices the order that walk first meets them, then
    // `isolated` (live vertices no face uses, kept in that order). Every other vertex without
    // faces (a removed one) is dropped, as are free slots. Twins stay paired, and every
    // face_halfedge() / vertex_halfedge() keeps pointing at the same combinatorial halfedge,
    // so no traversal changes. `map` gives old -> new ids (k_none for dropped elements) so the
    // caller can remap what it keeps; its capacity is reused across calls, as are the mesh's
    // own buffers. compact_numbered() changes nothing and returns false when `faces` is not
    // every live face exactly once, or the numbering does not cover every live edge and
    // vertex exactly once (it was made on another mesh, before a change, or missed faces).
    struct Renumbering {
        LargeVector<Index> halfedge, vertex, face;
        Index next_pair = 0, next_vertex = 0;  // the numbers number_face() gives next
    };
    void start_numbering(Renumbering& map) const;
    void number_face(Index start, Renumbering& map) const {
        Index h = start;
        do {
            if (map.halfedge[h] == k_none) {
                map.halfedge[h] = map.next_pair;
                map.halfedge[h ^ 1u] = map.next_pair + 1;
                map.next_pair += 2;
            }
            Index& v = map.vertex[m_he[h].to];
            if (v == k_none)
                v = map.next_vertex++;
            h = m_he[h].next;
        } while (h != start);
    }
    bool compact_numbered(std::span<const Index> faces, std::span<const Index> isolated,
                          Renumbering& map);
    std::size_t live_faces() const { return m_face_he.size() - m_free_faces.size(); }

    // Capacity for this many vertex, face and halfedge slots (the decoder, which knows roughly
    // how large the mesh will grow, avoids repeated reallocation). Changes no element.
    void reserve(std::size_t vertices, std::size_t faces, std::size_t halfedges);

  private:
    bool number_faces(std::span<const Index> faces, Renumbering& map) const;
    bool apply_renumbering(std::span<const Index> faces, std::span<const Index> isolated,
                           Renumbering& map);
    // The end of both remove_vertex() variants: `merged` takes the polygon, the spokes and v go.
    Index finish_vertex_removal(Index v, Index merged, std::span<const Index> spokes);
    Index new_face(bool hole);
    Index new_edge();
    void free_face(Index f);
    void free_edge(Index h);

    LargeVector<IVec3> m_positions;
    LargeVector<Index> m_vertex_he;
    // One record per halfedge, twins adjacent: a traversal step reads one cache line, not four.
    struct Halfedge {
        Index to, next, prev, face;
    };
    LargeVector<Halfedge> m_he;
    // compact_numbered() builds the renumbered arrays here and swaps them in, so the memory of one
    // LOD is reused by the next instead of being freed and faulted in again.
    LargeVector<Halfedge> m_spare_he;
    LargeVector<IVec3> m_spare_positions;
    LargeVector<Index> m_spare_vertex_he, m_spare_face_he;
    LargeVector<std::uint8_t> m_spare_face_hole;
    LargeVector<Index> m_face_he;
    LargeVector<std::uint8_t> m_face_hole;
    LargeVector<Index> m_free_faces, m_free_edges;
    LargeVector<std::uint32_t> m_stamp;  // per-vertex scratch for can_remove_edge
    std::uint32_t m_stamp_value = 0;
    std::uint64_t m_live_vertices = 0;
    std::uint64_t m_live_real_faces = 0;
};

}  // namespace pmc::codec

#pragma once
// One LOD chunk (Sections 3.1.2-3.1.4, 4.2): the symbols that turn LOD l-1 into LOD l, coded
// on the mesh of LOD l-1 by the same template for both directions (symbol_io.hpp):
//   1. face conquest: per non-hole face, "has a removed centre" (context: face degree and the
//      state of the face across the gate); for those faces, when boundary centres are allowed
//      and the face has exactly one hole edge, "the centre was on that edge" (decimation.hpp;
//      from format 11 a face with any hole edges says "the centre was on a hole edge", and one
//      with several then which: "is it this one?" for each but the last, from the gate);
//      from format 13, in a chunk that may have chord vertices (format.hpp's chords_allowed(),
//      decimation.hpp), each patch face then says whether its centre was one (context: on a
//      hole edge, an ear, or not); one inside the surface says which two
//      corners it joins, corner by corner from the gate; a chord's residual is taken against the
//      midpoint of those corners, has no curvature prediction, and its face's edges carry no edge
//      symbol (nothing was re-edged); a boundary centre whose hole edge has the end positions of an
//      earlier one's in this chunk (a seam pair's second half) then says "same residual as that
//      one" and, when so, codes none; otherwise the residual minus the curvature prediction (none
//      for a boundary centre), rotated into the patch's Frenet frame (tangential and normal
//      components modelled separately);
//   2. edge symbols: per edge with a patch face on a side and no hole face, "was inserted by
//      re-edging". Context: the degree of the face across, or that both faces are patches;
//      the patch face's degree, or from format 12 the angle a-c-b the edge subtends at the
//      patch face's centre c (put where its residual says); from format 12 also the sum of
//      the angles the face across has at a and b. An edge that re-edging inserted cut the
//      corner at c off a polygon: it subtends a wide angle at c and leaves the face across
//      narrow corners, where a triangle's edge subtends a narrow angle. The symbols come in
//      the face conquest's order: each patch face's edges from its gate, each edge at the
//      first patch face that has it. The paper conquers the edges with a FIFO of their own
//      (Section 3.1.3); only patch edges carry symbols, and that second full traversal of the
//      mesh, reading every halfedge again, cost more than it earned. Measured (format 3 -> 4):
//      corpus sizes +0.001% at 10 bits and +0.005% at 12, encode 1-4% and decode 6-7% faster
//      on the 1M-face meshes.
// The decoder then undoes the lifting, inserts the centres and removes the inserted edges
// (decoder.cpp); the encoder has already decimated and lifted before coding.

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "decimation.hpp"
#include "geometry.hpp"
#include "halfedge_mesh.hpp"
#include "large_array.hpp"
#include "lifting.hpp"
#include "lod_models.hpp"
#include "pmc/codec/status.hpp"
#include "stamp_set.hpp"

namespace pmc::codec {

struct LodCodingOptions {
    bool curvature_prediction = true;
    // The stream allows connectivity prediction: the chunk starts with one raw bit saying
    // whether this chunk uses it (Section 4.1's per-LOD switch). The encoder logs both choices
    // and writes the bit when it codes the log (decision_log.hpp).
    bool prediction_allowed = false;
    // Boundary vertices may be centres (format 10): a patch face with exactly one hole edge
    // carries a symbol saying whether its centre sits on that edge.
    bool boundary_centres = false;
    // From format 11 (boundary_centres too): every patch face with hole edges carries it, and
    // one with several says which edge the centre sits on.
    bool several_hole_edges = false;
    // From format 12: an edge symbol's context has the angle at its patch's centre.
    bool edge_angles = false;
    // From format 13, in a coarse LOD's chunk (format.hpp's chords_allowed()): every patch face
    // says whether its centre was a chord vertex (decimation.hpp), and which two corners it
    // joins.
    bool chords = false;
};

// What the encoder knows about the step it is coding (nullptr when decoding).
struct LodTruth {
    std::span<const PatchMark> face_patch;         // .step == stamp: patch face
    std::span<const std::uint32_t> edge_inserted;  // == stamp: inserted edge
    std::uint32_t stamp = 0;
};

// The angle a-c-b that patch edge a-b subtends at the patch's centre c (its prediction point
// plus its residual, on the mesh the chunk is coded on), in eighths of a half turn: 0 for
// under 22.5 degrees (and when c sits on a or b) to 7 for over 157.5. Only +, -, *, sqrt in
// double on integer inputs, so both sides agree. O(1).
int edge_angle_context(const IVec3& a, const IVec3& b, const DVec3& centre);
// The corners the face across patch edge a-b has at its ends (format 12): the sum of its angles
// at a (between b and `after_a`, the corner after a in that face) and at b (between a and
// `before_b`), in sixths of a full turn, 0 to 5. Re-edging that cut the corner at the centre
// off a polygon left it narrow corners there. Same arithmetic as edge_angle_context(); O(1).
int edge_ends_context(const IVec3& a, const IVec3& b, const IVec3& after_a, const IVec3& before_b);

// The chunk's content in conquest order (filled in both directions).
struct LodContent {
    LargeVector<PatchResidual> patches;    // face + world residual r_f
    LargeVector<Index> patch_truth_index;  // encoder: PatchMark::index of each patch
    LargeVector<Index> inserted_edges;     // a halfedge of each inserted edge
    // Every face the conquest visited (holes too), in order, which both sides renumber their
    // mesh by (HalfedgeMesh::compact_numbered with LodScratch::numbering); and (encoder only)
    // whether all real faces are convex, for the LOD record.
    LargeVector<Index> face_order;
    bool all_convex = true;
};

// The boundary centres a chunk has coded, by the positions of their hole edge's ends (either
// way round): a seam pair's second half finds its first (lod_chunk.hpp). Both sides walk the
// same conquest, so both find the same entries.
class BoundaryTwins {
  public:
    struct Entry {
        IVec3 low, high, residual;
    };
    void clear() {
        m_slots.clear();
        m_entries.clear();
        m_last = k_none;
    }
    // The entry of the edge (a, b) if an earlier centre had it; else adds it (its residual
    // comes with set_residual()) and returns nullptr.
    const Entry* find_or_add(const IVec3& a, const IVec3& b);
    void set_residual(const IVec3& residual) {
        if (m_last != k_none)
            m_entries[m_last].residual = residual;
    }

  private:
    std::unordered_map<std::uint64_t, Index> m_slots;  // hash of the edge -> its entry
    std::vector<Entry> m_entries;
    Index m_last = k_none;  // the entry find_or_add() added last
};

struct LodScratch {
    StampSet conquered, edge_done, vertex_done, face_patch;
    LargeVector<Index> queue;
    // The edges that carry a symbol, in coding order, recorded while each patch face is
    // conquered and its halfedge records are in cache (an edge pass that walked the patch
    // faces again after the whole conquest missed the cache on most of them; measured: encode
    // 5-6% faster on the 1M-face meshes): a halfedge of the patch face, that face, the face
    // across, the edge's length when connectivity prediction needs it, and its angle context.
    struct PatchEdge {
        Index halfedge, patch, across;
        double length;
        int group;  // parts of its context (lod_models.hpp): k_edge_groups,
        int ends;   // k_edge_end_contexts
    };
    LargeVector<PatchEdge> patch_edges;
    // The renumbering both sides compact the mesh by after the chunk, made as the conquest
    // visits each face (HalfedgeMesh::number_face), so compacting needs no walk of its own.
    HalfedgeMesh::Renumbering numbering;
    LargeVector<std::uint32_t> face_degree;  // filled by the face conquest, read by the edges
    LaplacianCache laplacians;               // curvature prediction, per chunk
    BoundaryTwins twins;
    std::vector<Index> hole_edges;  // a patch face's, from its gate
};

class LogWriter;
class SymbolReader;

// Codes one chunk in `models` (lod_models.hpp). Encoding (LogWriter) logs the decisions of
// both lanes, lane 0 without connectivity prediction and lane 1 with it; `models` only names
// the models then, it is not adapted. Decoding reads the prediction switch from the chunk and
// adapts `models`, which carry over to the next chunk. Decoding fails with corrupt_stream on
// impossible symbols or when more than `max_patches` patch faces appear. Work: O(faces + edges
// + patch sizes * valences).
template <typename Io>
Status code_lod_chunk(Io& io, const HalfedgeMesh& mesh, std::span<const Index> departures,
                      const LodTruth* truth, const LodCodingOptions& options,
                      std::uint64_t max_patches, LodModels& models, LodContent& content,
                      LodScratch& scratch);

extern template Status code_lod_chunk<LogWriter>(LogWriter&, const HalfedgeMesh&,
                                                 std::span<const Index>, const LodTruth*,
                                                 const LodCodingOptions&, std::uint64_t, LodModels&,
                                                 LodContent&, LodScratch&);
extern template Status code_lod_chunk<SymbolReader>(SymbolReader&, const HalfedgeMesh&,
                                                    std::span<const Index>, const LodTruth*,
                                                    const LodCodingOptions&, std::uint64_t,
                                                    LodModels&, LodContent&, LodScratch&);

// The ring of every patch in `patches` (the vertices of its face in `mesh`, a chord vertex's
// the two corners it joins, each named by
// names[vertex id]), as attribute_chunk.hpp predicts an inserted vertex's attributes from:
// ring i is ids[offsets[i] .. offsets[i + 1]). Both sides call it before the centres go in.
struct PatchRings {
    std::vector<std::uint32_t> offsets{0}, ids;
};
void append_patch_rings(const HalfedgeMesh& mesh, std::span<const PatchResidual> patches,
                        std::span<const Index> names, PatchRings& rings);
// The base mesh's vertices' rings, in decoded order (vertex_of[d] is the vertex id decoded d-th):
// each vertex's neighbours decoded before it, named by names[vertex id]; a vertex without one
// has the vertex decoded just before it (the first none).
void append_base_rings(const HalfedgeMesh& mesh, std::span<const Index> vertex_of,
                       std::span<const Index> names, PatchRings& rings);

// Largest residual or position magnitude a valid stream can hold; larger ones are corrupt.
inline constexpr std::int64_t k_max_coordinate = 1ll << 28;

}  // namespace pmc::codec

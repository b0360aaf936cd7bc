// The decoder driver (Section 3.2): check the header, rebuild the base mesh, then for each
// complete LOD chunk: check its CRC, decode face symbols and residuals, then edge symbols
// (lod_chunk.hpp); undo the lifting; insert the removed vertices (conquest order); remove the
// inserted edges (conquest order). Each LOD's counts must match the LOD table.

#include <algorithm>
#include <cstdlib>
#include <string>

#include "adaptive_quantization.hpp"
#include "attribute_layout.hpp"
#include "base_mesh.hpp"
#include "format.hpp"
#include "geometry.hpp"
#include "lifting.hpp"
#include "lod_chunk.hpp"
#include "pmc/codec/codec.hpp"
#include "quantize.hpp"
#include "restore_chunk.hpp"
#include "symbol_io.hpp"

namespace pmc::codec {
namespace {

Error corrupt_lod(std::size_t k, const std::string& what) {
    return make_error(ErrorCode::corrupt_stream, "LOD " + std::to_string(k) + ": " + what);
}

class Decoder {
  public:
    Decoder(const Header& header, HalfedgeMesh mesh, std::vector<Index> departures)
        : m_header(header), m_mesh(std::move(mesh)), m_departures(std::move(departures)) {
        sort_departure_edges();
        for (Index v = 0; v < m_mesh.vertex_slots(); ++v) {
            m_creation.push_back(v);
            if (m_mesh.vertex_halfedge(v) == k_none)
                m_isolated.push_back(v);
        }
    }

    // With `rings`, also gives each inserted vertex's ring (the creation numbers of its patch
    // face's vertices), in insertion order, for its attributes (attribute_chunk.hpp).
    Status apply_chunk(std::size_t k, std::span<const std::uint8_t> chunk, PatchRings* rings) {
        const ChunkEntry& entry = m_header.chunks[k];
        const ChunkEntry& coarser = m_header.chunks[k - 1];
        const std::uint64_t new_vertices = entry.vertices - coarser.vertices;
        SymbolReader reader(chunk);
        LodCodingOptions coding;
        coding.curvature_prediction = (m_header.flags & k_flag_curvature_prediction) != 0;
        coding.prediction_allowed = (m_header.flags & k_flag_connectivity_prediction) != 0;
        coding.boundary_centres = m_header.version >= k_boundary_centres_version;
        coding.several_hole_edges = m_header.version >= k_several_hole_edges_version;
        coding.edge_angles = m_header.version >= k_edge_angle_version;
        coding.chords = m_header.version >= k_chord_version &&
                        chords_allowed(entry.vertices, m_header.vertices);
        LodContent content;
        if (Status s = code_lod_chunk(reader, m_mesh, m_departures, nullptr, coding, new_vertices,
                                      m_models, content, m_scratch);
            !s.ok()) {
            return s.error().with_context("LOD " + std::to_string(k));
        }
        if (content.patches.size() != new_vertices) {
            return corrupt_lod(k, "decoded " + std::to_string(content.patches.size()) +
                                      " new vertices, the LOD table says " +
                                      std::to_string(new_vertices));
        }
        renumber(content);
        if (rings != nullptr) {
            *rings = PatchRings{};
            append_patch_rings(m_mesh, content.patches,
                               std::span<const Index>(m_creation.data(), m_creation.size()),
                               *rings);
        }
        // A step the encoder left unlifted (k_lod_unlifted, encoder.cpp's lift_step()) has
        // nothing to undo.
        if ((m_header.flags & k_flag_lifting) != 0 && (entry.flags & k_lod_unlifted) == 0) {
            apply_lifting(m_mesh, content.patches, LiftDirection::inverse, m_lift_sums,
                          m_header.version >= k_boundary_centres_version ? LiftBoundaries::still
                                                                         : LiftBoundaries::move);
        }
        for (const PatchResidual& p : content.patches) {
            const bool chord = p.chord_a != k_none;
            const Index chord_ends[2] = {chord ? m_mesh.to(p.chord_a) : k_none,
                                         chord ? m_mesh.to(p.chord_b) : k_none};
            const IVec3 b =
                chord ? midpoint(m_mesh.position(chord_ends[0]), m_mesh.position(chord_ends[1]))
                : p.hole_edge == k_none ? face_barycentre(m_mesh, p.face)
                                        : edge_midpoint(m_mesh, p.hole_edge);
            IVec3 pos;
            for (int a = 0; a < 3; ++a) {
                const std::int64_t c = static_cast<std::int64_t>(b[a]) + p.residual[a];
                if (std::abs(c) > k_max_coordinate)
                    return corrupt_lod(k, "position out of range");
                pos[a] = static_cast<std::int32_t>(c);
            }
            const Index v = m_mesh.insert_vertex(p.face, pos);
            m_creation.push_back(static_cast<Index>(m_creation.size()));
            if (p.hole_edge != k_none) {
                // A boundary centre: the fan's triangle on the hole edge goes back to the hole,
                // which regains the centre as a corner (decimation.hpp). The merge repeats no
                // vertex (the centre is new), but a departure edge must stay.
                if (std::binary_search(m_departure_edges.begin(), m_departure_edges.end(),
                                       p.hole_edge >> 1)) {
                    return corrupt_lod(k, "a departure edge is given to a hole");
                }
                m_mesh.remove_edge(m_mesh.twin(p.hole_edge));
            }
            if (chord) {
                // A chord vertex keeps only its spokes to the two corners it joins: the others
                // go, and the fan's triangles merge into its two faces (an ear's one).
                m_spokes.clear();
                const Index h0 = m_mesh.vertex_halfedge(v);
                Index h = h0;
                do {
                    const Index u = m_mesh.to(h);
                    if (u != chord_ends[0] && u != chord_ends[1])
                        m_spokes.push_back(h);
                    h = m_mesh.rotate(h);
                } while (h != h0);
                for (const Index s : m_spokes) {
                    if (!m_mesh.can_remove_edge(s))
                        return corrupt_lod(k, "impossible chord");
                    m_mesh.remove_edge(s);
                }
            }
        }
        for (const Index h : content.inserted_edges) {
            // Departure edges are original at every LOD; a stream that removes one is forged,
            // and the conquests of the next LOD would start from a dead halfedge.
            if (std::binary_search(m_departure_edges.begin(), m_departure_edges.end(), h >> 1)) {
                return corrupt_lod(k, "a departure edge is marked as inserted");
            }
            if (!m_mesh.can_remove_edge(h))
                return corrupt_lod(k, "impossible edge removal");
            m_mesh.remove_edge(h);
        }
        if (m_mesh.live_real_faces() != entry.faces) {
            return corrupt_lod(k, "face count disagrees with the LOD table");
        }
        return {};
    }

    // An adaptive-quantization LOD: one more bit for every coordinate.
    Status apply_refinement(std::size_t k, std::span<const std::uint8_t> chunk) {
        const ChunkEntry& entry = m_header.chunks[k];
        const ChunkEntry& coarser = m_header.chunks[k - 1];
        if (entry.vertices != coarser.vertices || entry.faces != coarser.faces) {
            return corrupt_lod(k, "a refinement LOD changes the mesh counts");
        }
        const std::vector<Index> order =
            refinement_order(m_mesh, m_departures, m_isolated, m_scratch.conquered,
                             m_scratch.vertex_done, m_scratch.queue);
        SymbolReader reader(chunk);
        if (Status s = code_refinement(reader, m_mesh, order); !s.ok()) {
            return s.error().with_context("LOD " + std::to_string(k));
        }
        return {};
    }

    // Vertices in creation order (format.hpp), whatever renumber() did to their ids.
    Mesh output(const Grid& grid) const {
        std::vector<Vec3d> positions(m_mesh.vertex_slots());
        for (Index v = 0; v < m_mesh.vertex_slots(); ++v) {
            positions[m_creation[v]] = grid.position(m_mesh.position(v));
        }
        return m_mesh.to_mesh(positions, m_creation);
    }

  private:
    void sort_departure_edges() {
        m_departure_edges.clear();
        for (const Index d : m_departures)
            m_departure_edges.push_back(d >> 1);
        std::sort(m_departure_edges.begin(), m_departure_edges.end());
    }

    // Renumbers the coarse mesh in the conquest order the chunk just walked (as the encoder
    // does), so lifting, insertion and edge removal, and the next chunk's conquests, walk
    // memory mostly forwards; then remaps every id the decoder holds. Ids never affect what
    // is decoded; vertices keep their creation index for the output.
    void renumber(LodContent& content) {
        HalfedgeMesh::Renumbering& map = m_scratch.numbering;
        if (!m_mesh.compact_numbered(content.face_order, m_isolated, map))
            return;
        for (PatchResidual& p : content.patches) {
            p.face = map.face[p.face];
            if (p.hole_edge != k_none)
                p.hole_edge = map.halfedge[p.hole_edge];
            if (p.chord_a != k_none) {
                p.chord_a = map.halfedge[p.chord_a];
                p.chord_b = map.halfedge[p.chord_b];
            }
        }
        for (Index& h : content.inserted_edges)
            h = map.halfedge[h];
        for (Index& d : m_departures)
            d = map.halfedge[d];
        sort_departure_edges();
        for (Index& v : m_isolated)
            v = map.vertex[v];
        m_renumbered_creation.assign(m_mesh.vertex_slots(), 0);
        for (Index v = 0; v < map.vertex.size(); ++v) {
            if (map.vertex[v] != k_none)  // the decoder never drops a vertex: all are kept
                m_renumbered_creation[map.vertex[v]] = m_creation[v];
        }
        std::swap(m_creation, m_renumbered_creation);
    }

    const Header& m_header;
    HalfedgeMesh m_mesh;
    std::vector<Index> m_departures;
    std::vector<Index> m_departure_edges;  // sorted edge ids
    LodScratch m_scratch;
    LodModels m_models;  // carried from chunk to chunk (lod_models.hpp)
    LiftSums m_lift_sums;
    std::vector<Index> m_isolated;  // base vertices no face uses (they never gain faces)
    std::vector<Index> m_spokes;    // apply_chunk()'s scratch: a chord vertex's spokes to drop
    LargeVector<Index> m_creation;  // creation index (output number) of every vertex id
    LargeVector<Index> m_renumbered_creation;
};

}  // namespace

Result<Decoded> decode(std::span<const std::uint8_t> prefix, const DecodeLimits& limits) {
    PMC_TRY_ASSIGN(Header header, read_header(prefix));
    for (std::size_t k = 0; k < header.chunks.size(); ++k) {
        const ChunkEntry& c = header.chunks[k];
        if (c.vertices > limits.max_vertices || c.faces > limits.max_faces) {
            return make_error(ErrorCode::limit_exceeded,
                              "LOD " + std::to_string(k) + " has " + std::to_string(c.vertices) +
                                  " vertices and " + std::to_string(c.faces) +
                                  " faces, beyond the decoder's limits");
        }
    }
    if (header.chunks.empty())
        return base_mesh_cut(header, prefix.size());
    // The finest LOD that is complete in the prefix (read_header() checked each record's CRC)
    // and allowed by the limits.
    const std::size_t reachable = static_cast<std::size_t>(
        std::min<std::uint64_t>(header.chunks.size(), std::uint64_t{limits.max_lod} + 1));
    const std::uint64_t end_of_reachable = header.chunks[reachable - 1].end;
    auto chunk_bytes = [&](std::size_t k) {
        return prefix.subspan(static_cast<std::size_t>(header.chunks[k].chunk_offset),
                              static_cast<std::size_t>(header.chunks[k].bytes));
    };
    // A chunk without its attributes' part, and that part (format.hpp).
    auto geometry_bytes = [&](std::size_t k) {
        return chunk_bytes(k).first(header.chunks[k].bytes - header.chunks[k].attribute_bytes);
    };
    auto attribute_bytes = [&](std::size_t k) {
        return chunk_bytes(k).last(header.chunks[k].attribute_bytes);
    };
    PMC_TRY_ASSIGN(
        DecodedBaseMesh base,
        decode_base_mesh(geometry_bytes(0), header.chunks[0].vertices, header.chunks[0].faces,
                         (header.flags & k_flag_base_coincidences) != 0 ? Coincidences::coded
                                                                        : Coincidences::none,
                         header.version >= 9 ? BaseCoding::gates : BaseCoding::listed,
                         header.version >= k_base_neighbour_mean_version));
    // The progressive attributes' rows of every decoded vertex, in creation order.
    const bool attributes = limits.attributes && (header.flags & k_flag_attributes) != 0;
    CodeRows rows;
    rows.channels = attributes ? surface_channels(header.attributes) : 0;
    rows.normals = surface_normal_channels(header.attributes);
    PatchRings rings;
    if (rows.channels > 0) {
        std::vector<Index> identity(base.mesh.vertex_slots());
        for (Index v = 0; v < identity.size(); ++v)
            identity[v] = v;
        append_base_rings(base.mesh, identity, identity, rings);
        if (Status s = decode_ring_codes(attribute_bytes(0), rings.offsets, rings.ids, rows);
            !s.ok())
            return s.error().with_context("LOD 0");
    }
    // With adaptive quantization the base mesh is on a coarser grid: one bit per refinement
    // LOD in the whole stream (read_header() checked the count against the table).
    int precision = header.bits - static_cast<int>(header.refinements);
    // Room for the finest reachable LOD up front, so the mesh grows without reallocating. The
    // counts are the header's claim, so the reservation is capped in proportion to the bytes
    // actually present: a forged header cannot make the decoder allocate more than a small
    // multiple of its input (beyond the cap the vectors simply grow as usual).
    {
        const ChunkEntry& last = header.chunks[reachable - 1];
        const std::uint64_t cap = 64 * static_cast<std::uint64_t>(end_of_reachable);
        const std::uint64_t v = std::min<std::uint64_t>(last.vertices, cap);
        const std::uint64_t f = std::min<std::uint64_t>(last.faces, cap);
        // Holes and components aside, a closed mesh has V + F - 2 edges.
        base.mesh.reserve(v, f + f / 8 + 16, 2 * (v + f) + 64);
    }
    Decoder decoder(header, std::move(base.mesh), std::move(base.departures));
    // The restore LOD is the last (read_header() checked): it applies to the output mesh.
    const bool restore = (header.chunks[reachable - 1].flags & k_lod_restore) != 0;
    for (std::size_t k = 1; k + (restore ? 1 : 0) < reachable; ++k) {
        if ((header.chunks[k].flags & k_lod_refinement) != 0) {
            PMC_TRY(decoder.apply_refinement(k, chunk_bytes(k)));
            ++precision;
        } else {
            PMC_TRY(
                decoder.apply_chunk(k, geometry_bytes(k), rows.channels > 0 ? &rings : nullptr));
            if (rows.channels > 0) {
                if (Status s =
                        decode_ring_codes(attribute_bytes(k), rings.offsets, rings.ids, rows);
                    !s.ok())
                    return s.error().with_context("LOD " + std::to_string(k));
            }
        }
    }
    Grid grid;
    grid.min = {header.min[0], header.min[1], header.min[2]};
    grid.step = header.step;
    grid.bits = header.bits;
    grid.coarsening = header.bits - precision;
    Decoded out;
    out.mesh = decoder.output(grid);
    if (restore) {
        const std::size_t k = reachable - 1;
        const Coordinates coordinates = (header.flags & k_flag_exact_positions) != 0
                                            ? Coordinates::exact
                                            : Coordinates::quantized;
        RestoredSurface restored;
        if (Status s = apply_restore(geometry_bytes(k), header.chunks[k].vertices,
                                     header.chunks[k].faces, coordinates, out.mesh, &restored);
            !s.ok()) {
            return s.error().with_context("LOD " + std::to_string(k));
        }
        if (attributes) {
            if (Status s = attach_restored_attributes(attribute_bytes(k), header.attributes, rows,
                                                      restored, out.mesh);
                !s.ok())
                return s.error().with_context("LOD " + std::to_string(k));
        }
    } else if (attributes) {
        if (Status s = attach_surface_attributes(header.attributes, rows, out.mesh); !s.ok())
            return s.error().with_context("LOD " + std::to_string(reachable - 1));
    }
    if (attributes)
        out.mesh.metadata = header.metadata;
    out.lod = static_cast<std::uint32_t>(reachable - 1);
    out.lod_count = static_cast<std::uint32_t>(header.lod_count);
    out.complete = reachable == header.lod_count;
    out.info = stream_info(header);
    return out;
}

}  // namespace pmc::codec

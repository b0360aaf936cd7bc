// The encoder driver (Section 3.1): validate, quantize, build the mesh in the input's conquest
// order (input_order.hpp), then repeat decimation step -> lifting -> chunk pass (logged,
// decision_log.hpp) until nothing can be removed; code the base mesh; range-code the logged
// chunks coarsest first, the models carrying over from chunk to chunk; lay out the stream
// coarsest first (format.hpp).

#include <algorithm>
#include <cassert>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>

#include "adaptive_quantization.hpp"
#include "attribute_layout.hpp"
#include "base_mesh.hpp"
#include "corner_twins.hpp"
#include "decimation.hpp"
#include "decision_log.hpp"
#include "face_conquest.hpp"
#include "format.hpp"
#include "geometry.hpp"
#include "halfedge_mesh.hpp"
#include "input_order.hpp"
#include "lifting.hpp"
#include "lod_chunk.hpp"
#include "lod_distortion.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/validate.hpp"
#include "quantize.hpp"
#include "restore_chunk.hpp"
#include "surface_cut.hpp"
#include "symbol_io.hpp"

namespace pmc::codec {
namespace {

constexpr std::uint64_t k_convex_phase_divisor = 8;
// The share of the candidate centres a gated step lets go, cheapest first (set_error_gate()).
constexpr double k_error_gate_share = 0.5;
// The share a step above half the input's vertices lets go, but the finest (set_error_gate()).
constexpr double k_fine_gate_share = 0.9;
// In an input of fewer than k_small_input_vertices, a step among fewer live vertices than
// k_small_lod_vertices is made only when it removes at least k_min_step_centres
// (decimate_all()).
constexpr std::uint64_t k_small_input_vertices = 4096;
constexpr std::uint64_t k_small_lod_vertices = 256;
constexpr std::uint64_t k_min_step_centres = 6;
constexpr std::uint64_t k_min_large_step_centres = 2;
// Below 1 / k_small_base_divisor of the input's vertices, a large input's LOD 0 is far below 1%
// of its stream already: its steps there must remove k_min_step_centres too.
constexpr std::uint64_t k_small_base_divisor = 512;
// And any step there at least 1 / k_min_step_divisor of the live vertices.
constexpr std::uint64_t k_min_step_divisor = 16;
// A step that removes at least 2 / k_regular_step_divisor of the live vertices (a quad mesh's
// every other vertex) follows a regular pattern, which the gate would break.
constexpr std::uint64_t k_regular_step_divisor = 5;
// A gated step must remove at least 1 / k_min_gated_step of the live vertices.
constexpr std::uint64_t k_min_gated_step = 16;

struct LodRecord {
    std::uint64_t vertices = 0, faces = 0;
    bool convex = false;
    std::optional<SurfaceDistance> distortion;
};

// What the restore LOD restores (restore_chunk.hpp): an input that is not a 2-manifold
// surface and the surface it was cut into, or an input whose coordinates are kept exactly
// (its surface is itself, uncut).
struct RestoreSource {
    const Mesh& input;
    const Mesh& surface;
    const SurfaceCut* cut = nullptr;  // null: the input is its own surface
    Coordinates coordinates = Coordinates::quantized;
};

// The input's attributes and metadata lines (attribute_layout.hpp): the plans, and the rows of
// the progressive ones at every surface vertex.
struct SurfaceAttributes {
    const Mesh& input;
    std::span<const AttributePlan> plans;
    CodeRows rows;
};

struct StepChunk {
    explicit StepChunk(const LodModels& layout) : log(layout) {}
    std::vector<std::uint8_t> bytes;  // refinement chunks at once, the others by code_logs()
    bool refinement = false;          // an adaptive-quantization LOD (one more bit of precision)
    bool lifted = false;              // its step's lifting was applied (lifting.hpp)
    DecisionLog log;                  // a decimation chunk until it is coded
    LargeVector<Index> inserted_vertices;  // input vertex ids, in decoder insertion order
    std::uint64_t connectivity_bits = 0, geometry_bits = 0;
    // With attributes: each inserted vertex's ring (its patch face's vertices, input ids), and
    // the size of the attributes' part appended to `bytes`.
    PatchRings rings;
    std::uint64_t attribute_bytes = 0;
};

class Encoder {
  public:
    // `mesh` is laid out in the input's conquest order (input_order.hpp): its faces 0 ..
    // input_faces - 1 are the input's, each component starting at a face in component_starts,
    // and original[v] is the input id of vertex v.
    Encoder(HalfedgeMesh mesh, const Mesh& input, const Grid& grid, const EncodeOptions& options,
            double volume, std::span<const Index> component_starts, LargeVector<Index> original)
        : m_mesh(std::move(mesh)),
          m_options(options),
          m_grid(grid),
          m_precision(options.bits),
          m_volume(volume),
          m_original(std::move(original)) {
        if (options.measure_distortion)
            m_distortion.emplace(input, options.distortion_samples, options.concurrency);
        m_lods.push_back(input_record(static_cast<Index>(input.face_count()), component_starts));
        if (m_options.lifting)
            m_state.lift_sums = &m_lift_sums;
        if (m_options.error_driven_decimation) {
            initial_quadrics(m_mesh, m_quadrics);
            m_state.quadrics = &m_quadrics;
        }
        fit_state(m_mesh, m_state);
        m_state.boundary_centres = true;
        m_state.several_hole_edges = true;
        for (const Index d : m_departures) {
            m_state.fixed[m_mesh.from(d)] = k_vertex_departure;
            m_state.fixed[m_mesh.to(d)] = k_vertex_departure;
        }
        for (Index v = 0; v < m_mesh.vertex_slots(); ++v) {
            if (m_mesh.vertex_halfedge(v) == k_none)
                m_isolated.push_back(v);
        }
    }

    // Holds the vertices of the cut (surface_cut.hpp): copies of an input vertex, the vertex
    // they copy, and both ends of every boundary edge the cut made (an input edge that more
    // than one face uses: a seam's tip has no copy), so that no boundary centre opens a seam
    // the restore LOD closes only at the end (decimation.hpp). Before decimate_all().
    // Work: O(input corners) with a hash table of the input's edges.
    void hold_cut_vertices(const Mesh& input, const SurfaceCut& cut) {
        if (cut.cut_edges == 0 && cut.copy_of.empty())
            return;
        m_cut = &cut;
        auto input_vertex = [&](Index v) { return cut.input_vertex(m_original[v]); };
        auto edge_key = [](std::uint64_t a, std::uint64_t b) {
            return a < b ? a << 32 | b : b << 32 | a;
        };
        std::unordered_map<std::uint64_t, std::uint32_t> uses;
        uses.reserve(input.face_indices.size());
        for (std::size_t f = 0; f + 1 < input.face_offsets.size(); ++f) {
            const std::uint32_t begin = input.face_offsets[f], end = input.face_offsets[f + 1];
            for (std::uint32_t c = begin; c < end; ++c) {
                const std::uint32_t next = c + 1 == end ? begin : c + 1;
                ++uses[edge_key(input.face_indices[c], input.face_indices[next])];
            }
        }
        // The surface vertices of each input vertex: one, or more where the cut made copies.
        std::vector<std::uint32_t>& count = m_surface_vertices;
        count.assign(cut.input_vertex_count(), 1);
        for (const std::uint32_t i : cut.copy_of)
            ++count[i];
        std::vector<Index> first(count.size(), k_none);
        m_state.partner.assign(m_mesh.vertex_slots(), k_none);
        auto hold = [&](Index v) {
            if (m_state.fixed[v] == k_vertex_free)
                m_state.fixed[v] = k_vertex_cut;
        };
        for (Index v = 0; v < m_mesh.vertex_slots(); ++v) {
            const std::uint32_t i = input_vertex(v);
            if (count[i] < 2)
                continue;
            if (m_state.fixed[v] == k_vertex_free)
                m_state.fixed[v] = k_vertex_copy;
            if (count[i] != 2)
                continue;
            if (first[i] == k_none) {
                first[i] = v;
            } else {
                m_state.partner[v] = first[i];
                m_state.partner[first[i]] = v;
            }
        }
        for (Index f = 0; f < m_mesh.face_slots(); ++f) {
            if (!m_mesh.face_alive(f) || !m_mesh.is_hole(f))
                continue;
            const Index h0 = m_mesh.face_halfedge(f);
            Index h = h0;
            do {
                const Index u = m_mesh.from(h), w = m_mesh.to(h);
                const auto found = uses.find(edge_key(input_vertex(u), input_vertex(w)));
                if (found != uses.end() && found->second > 1) {
                    hold(u);
                    hold(w);
                }
                h = m_mesh.next(h);
            } while (h != h0);
        }
    }

    // The input's vertex count, when the stream restores an input other than the surface
    // decimated (set before decimate_all()); the header's count (stream_header()).
    void set_restored_vertices(std::uint64_t n) { m_restored_vertices = n; }
    std::uint64_t stream_vertices() const {
        return m_restored_vertices != 0 ? m_restored_vertices : m_lods.front().vertices;
    }

    // The stream carries these attributes (set before decimate_all()).
    void set_attributes(const SurfaceAttributes* attributes) { m_attributes = attributes; }

    void decimate_all() {
        ConvexOnly phase = ConvexOnly::yes;
        for (;;) {
            if (should_quantize()) {
                m_chunks.push_back(quantization_step());
                m_lods.push_back(record());
                continue;
            }
            // A convex-only step is made only when it would remove at least 1/8 of the live
            // vertices (counted by a dry run); the first that would not ends the phase. On
            // noisy or irregular meshes the convex rule removes little per step, and each step
            // costs a pass over the whole mesh and a chunk's symbols for every face. Measured
            // on the corpus at 12 bits, against ending the phase after such a step had been
            // made: 806 -> 779 LODs in all, mean 22.18 -> 22.15 bpv (16.94 -> 16.91 at 10
            // bits; at 12 bits 10 meshes grew by up to 0.21 bpv, 19 shrank). 1.31M-face bumpy
            // sphere, whose first convex step removed 6% of the vertices: 2,092,682 -> 1,895,308
            // bytes. The dry run gives up after a quarter of the mesh when it is well behind
            // the pace it needs (convex_step_pays()): that sphere's dry run was 6% of its
            // encode, and the corpus's total size changed by -0.005% at 10 bits, -0.003% at 12.
            const std::uint64_t live = m_mesh.live_vertices();
            // Chord vertices (decimation.hpp) go in the coarse steps only (format.hpp).
            m_state.chords = chords_allowed(live, stream_vertices());
            if (m_state.quadrics != nullptr)
                set_error_gate(live);
            if (phase == ConvexOnly::yes && !m_last_convex_step_large) {
                // count < live / 8 <=> count < ceil(live / 8); the dry run stops there.
                const std::uint64_t enough =
                    (live + k_convex_phase_divisor - 1) / k_convex_phase_divisor;
                if (!convex_step_pays(m_mesh, m_departures, m_state, enough))
                    phase = ConvexOnly::no;
            }
            // In a small mesh, a step near the base mesh that the gate leaves open to every
            // interior vertex must remove at least k_min_step_centres vertices (by a dry run):
            // each LOD's record (its entry, checksum and coder flush) costs about as much as a
            // few base mesh vertices, so a smaller step makes the stream larger for a LOD barely
            // coarser than the one after it. A gated step is made however small, so that the
            // costly vertices still wait for the last steps. A large mesh keeps smaller steps,
            // down to k_min_large_step_centres, until its base mesh is small against its stream
            // (k_small_base_divisor): a small LOD 0 (the first thing a viewer fetches) is worth
            // a few bytes more in all, but a LOD of one more vertex costs its record, about
            // three base mesh vertices. And every step there removes 1/16 of the live vertices
            // at least: more, smaller LODs near the base push every finer LOD's end further, so
            // a budget of a few percent of the stream buys a coarser LOD.
            const std::uint64_t min_centres =
                std::max(m_lods.front().vertices < k_small_input_vertices ||
                                 live * k_small_base_divisor < stream_vertices()
                             ? k_min_step_centres
                             : k_min_large_step_centres,
                         live / k_min_step_divisor);
            if (live < k_small_lod_vertices &&
                (m_state.quadrics == nullptr ||
                 m_state.max_cost == std::numeric_limits<float>::infinity()) &&
                count_centres(m_mesh, m_departures, m_state, phase, min_centres) < min_centres) {
                if (!widen_step(phase))
                    break;
                continue;
            }
            const DecimationResult& step = decimation_step(m_mesh, m_departures, m_state, phase);
            // After a convex step that removed at least twice the threshold, the next one is
            // made without a dry run: on regular meshes the convex rule keeps removing about
            // as much per step (half the vertices of a quad mesh), and the dry run would cost
            // a quarter of a step each time to say so.
            m_last_convex_step_large = phase == ConvexOnly::yes &&
                                       step.patches.size() * k_convex_phase_divisor >= 2 * live;
            m_regular_pattern = step.patches.size() * k_regular_step_divisor >= 2 * live;
            if (step.patches.empty()) {
                if (!widen_step(phase))
                    break;
                continue;
            }
            m_open_gate = false;
            m_chord_vertices += step.chords;
            m_ear_vertices += step.ears;
            m_chunks.push_back(code_step(step));
            m_decimated = true;
            m_lods.push_back(record_coded());
        }
        if (m_distortion)
            m_distortion->finish();  // measured while the logs are coded
    }

    // After a step that found (too) few centres: the next tries more, with the gate open if it
    // held some back, else without the convex rule; false when there is nothing left to try.
    bool widen_step(ConvexOnly& phase) {
        if (m_state.quadrics != nullptr &&
            (m_state.max_cost != std::numeric_limits<float>::infinity() ||
             m_state.max_boundary_cost != std::numeric_limits<float>::infinity())) {
            m_open_gate = true;
            return true;
        }
        if (phase == ConvexOnly::no)
            return false;
        phase = ConvexOnly::no;
        return true;
    }

    // The error gate of the next step (decimation.hpp, removal_cost.hpp): once fewer than half
    // the input's vertices are left, only the cheapest half of the candidates may go. Above
    // that the steps hold back only the costliest tenth (k_fine_gate_share), and the finest
    // step nothing: the fine steps hold most of the stream's bits, and the regular pattern of
    // centres the conquest finds there codes cheapest, while the surface each of their
    // removals moves is small; but a crease or a corner removed there is missing from every
    // LOD but the last. The quadrics follow every removal all the same. A step the gate left
    // empty is made again without it (m_open_gate), so the gate never stops the decimation
    // short of where the mesh allows.
    void set_error_gate(std::uint64_t live) {
        constexpr float open = std::numeric_limits<float>::infinity();
        if (m_open_gate || m_regular_pattern || 2 * live >= m_lods.front().vertices) {
            fit_state(m_mesh, m_state);
            m_state.max_cost = open;
            m_state.max_boundary_cost = open;
            // Boundary centres pass the gate all the same (decimation.hpp), unless it opened
            // because it held back every centre.
            if (!m_open_gate && m_mesh.live_faces() > m_mesh.live_real_faces()) {
                measure_removal_costs(m_mesh, m_state, k_error_gate_share);
                m_state.max_boundary_cost = m_state.max_cost;
                m_state.max_cost = open;
            }
            if (!m_open_gate && !m_regular_pattern && m_decimated) {
                const float boundary = m_state.max_boundary_cost;
                measure_removal_costs(m_mesh, m_state, k_fine_gate_share);
                m_state.max_boundary_cost = boundary;
            }
            return;
        }
        measure_removal_costs(m_mesh, m_state, k_error_gate_share);
        m_state.max_boundary_cost = m_state.max_cost;
        // A gate that leaves too little to remove would make a LOD, a pass over the mesh and a
        // symbol for every face for a handful of vertices: it opens instead.
        const std::uint64_t enough = (live + k_min_gated_step - 1) / k_min_gated_step;
        if (count_centres(m_mesh, m_departures, m_state, ConvexOnly::no, enough) < enough) {
            m_state.max_cost = open;
            m_state.max_boundary_cost = open;
        }
    }

    // Codes the logged chunks coarsest first, as the decoder will meet them, so each starts
    // from the model state the previous one left (lod_models.hpp). With connectivity
    // prediction allowed, each chunk is coded in the lane that measures fewer bits, ties going
    // to lane 0 (Section 4.1: prediction loses on irregular LODs).
    void code_logs() {
        LodModels models;
        const bool switchable = m_options.connectivity_prediction;
        for (std::size_t i = m_chunks.size(); i-- > 0;) {
            StepChunk& chunk = m_chunks[i];
            if (chunk.refinement)
                continue;
            const int lane = switchable ? chunk.log.cheaper_lane(models) : 0;
            DecisionLog::Coded coded = chunk.log.code(lane, switchable, models);
            chunk.log.release();
            chunk.bytes = std::move(coded.bytes);
            chunk.connectivity_bits = static_cast<std::uint64_t>(coded.connectivity_bits);
            chunk.geometry_bits = static_cast<std::uint64_t>(coded.geometry_bits);
        }
    }

    Result<Encoded> assemble(const RestoreSource* restore) {
        take_distortion();
        m_base_coincidences =
            restore != nullptr && restore->cut != nullptr && !restore->cut->copy_of.empty();
        // Coincident base vertices are the copies (base_mesh.hpp), known by their input vertex.
        std::vector<Index> copy_key;
        if (m_base_coincidences) {  // then hold_cut_vertices() has counted the copies
            copy_key.assign(m_mesh.vertex_slots(), k_none);
            for (Index v = 0; v < m_mesh.vertex_slots(); ++v) {
                const std::uint32_t i = m_cut->input_vertex(m_original[v]);
                if (m_surface_vertices[i] > 1)
                    copy_key[v] = i;
            }
        }
        EncodedBaseMesh base =
            encode_base_mesh(m_mesh, m_departures, m_isolated,
                             m_base_coincidences ? Coincidences::coded : Coincidences::none,
                             BaseCoding::gates, copy_key);
        PatchRings base_rings;
        if (m_attributes != nullptr && m_attributes->rows.channels > 0) {
            append_base_rings(m_mesh, base.vertex_order,
                              std::span<const Index>(m_original.data(), m_original.size()),
                              base_rings);
        }
        Encoded out;
        out.vertex_order = std::move(base.vertex_order);
        for (Index& v : out.vertex_order)
            v = m_original[v];
        for (std::size_t i = m_chunks.size(); i-- > 0;) {
            const auto& v = m_chunks[i].inserted_vertices;
            out.vertex_order.insert(out.vertex_order.end(), v.begin(), v.end());
        }
        if (m_attributes != nullptr)
            out.stats.attribute_bytes = code_attributes(out.vertex_order, base_rings, base);
        if (restore != nullptr)
            PMC_TRY(code_restore(*restore, out));
        Header header = stream_header(base.bytes);
        out.bytes = write_header(header);
        header.size = out.bytes.size();
        out.stats.base_mesh_bytes = base.bytes.size();
        out.stats.chord_vertices = m_chord_vertices;
        out.stats.ear_vertices = m_ear_vertices;
        // Each record: the LOD's entry, its chunk, and their CRC (format.hpp).
        const auto append_record = [&](std::size_t k, std::span<const std::uint8_t> chunk) {
            out.stats.header_bytes +=
                codec::append_record(out.bytes, header.flags, header.chunks[k],
                                     k == 0 ? nullptr : &header.chunks[k - 1], chunk);
        };
        out.stats.header_bytes = header.size;
        append_record(0, base.bytes);
        for (std::size_t i = m_chunks.size(); i-- > 0;)
            append_record(m_chunks.size() - i, m_chunks[i].bytes);
        if (m_restore_record)
            append_record(header.chunks.size() - 1, m_restore_chunk);
        out.info = stream_info(header);
        for (const StepChunk& c : m_chunks) {
            out.stats.connectivity_bits += c.connectivity_bits;
            out.stats.geometry_bits += c.geometry_bits;
        }
        return out;
    }

    // Appends the attributes' parts of the base mesh and of every decimation chunk
    // (attribute_chunk.hpp); `decoded` is the surface vertex of every decoded vertex, base_rings
    // the base vertices' (append_base_rings(), over surface vertices). Returns their size.
    std::uint64_t code_attributes(std::span<const std::uint32_t> decoded,
                                  const PatchRings& base_rings, EncodedBaseMesh& base) {
        const CodeRows& rows = m_attributes->rows;
        if (rows.channels == 0)
            return 0;
        const std::vector<std::uint8_t> base_part = encode_ring_codes(
            rows, decoded.first(m_lods.back().vertices), base_rings.offsets, base_rings.ids);
        base.bytes.insert(base.bytes.end(), base_part.begin(), base_part.end());
        m_base_attribute_bytes = base_part.size();
        std::uint64_t total = base_part.size();
        for (StepChunk& chunk : m_chunks) {
            if (chunk.refinement)
                continue;
            const std::vector<std::uint8_t> part =
                encode_ring_codes(rows,
                                  std::span<const std::uint32_t>(chunk.inserted_vertices.data(),
                                                                 chunk.inserted_vertices.size()),
                                  chunk.rings.offsets, chunk.rings.ids);
            chunk.bytes.insert(chunk.bytes.end(), part.begin(), part.end());
            chunk.attribute_bytes = part.size();
            total += part.size();
        }
        return total;
    }

  private:
    // The restore LOD (restore_chunk.hpp) after the surface's finest; `out.vertex_order` holds
    // the surface vertex of every decoded vertex, and gets the input vertex of every output
    // vertex.
    Status code_restore(const RestoreSource& restore, Encoded& out) {
        const std::vector<IVec3> cells = quantize(restore.surface.positions, m_grid);
        const std::size_t decoded = out.vertex_order.size();
        const std::size_t n = restore.input.vertex_count();
        std::vector<Vec3d> positions(decoded);
        std::vector<std::uint32_t> input(decoded);
        for (std::size_t i = 0; i < decoded; ++i) {
            const Index s = out.vertex_order[i];
            positions[i] = m_grid.position(cells[s]);
            input[i] = s < n ? s : restore.cut->copy_of[s - n];
        }
        RestoreInput coding{restore.input, positions, input, {}, {}, {}, {}, restore.coordinates};
        if (restore.cut != nullptr) {
            coding.surface_faces = restore.cut->surface_faces;
            coding.flipped_faces = restore.cut->flipped_faces;
            coding.loose_faces = restore.cut->loose_faces;
            coding.repeated_faces = restore.cut->repeated_faces;
        }
        PMC_TRY_ASSIGN(EncodedRestore coded, encode_restore(coding));
        m_restore_chunk = std::move(coded.bytes);
        if (m_attributes != nullptr) {
            std::vector<std::uint32_t> output_of_input(n);
            for (std::uint32_t o = 0; o < coded.output_order.size(); ++o)
                output_of_input[coded.output_order[o]] = o;
            std::vector<std::uint32_t> all_faces;
            if (restore.cut == nullptr) {
                all_faces.resize(restore.input.face_count());
                for (std::uint32_t f = 0; f < all_faces.size(); ++f)
                    all_faces[f] = f;
            }
            const SurfaceCut* cut = restore.cut;
            std::vector<Vec3d> output_positions(n);
            for (std::size_t v = 0; v < n; ++v) {
                output_positions[v] = restore.coordinates == Coordinates::exact
                                          ? restore.input.positions[v]
                                          : m_grid.position(cells[v]);
            }
            const std::vector<std::uint8_t> part = encode_restore_attributes(
                restore.input, m_attributes->plans, output_of_input, output_positions,
                cut != nullptr ? std::span<const std::uint32_t>(cut->surface_faces) : all_faces,
                cut != nullptr ? std::span<const std::uint32_t>(cut->loose_faces)
                               : std::span<const std::uint32_t>(),
                cut != nullptr
                    ? std::span<const std::pair<std::uint32_t, std::uint32_t>>(cut->repeated_faces)
                    : std::span<const std::pair<std::uint32_t, std::uint32_t>>());
            m_restore_chunk.insert(m_restore_chunk.end(), part.begin(), part.end());
            m_restore_attribute_bytes = part.size();
            out.stats.attribute_bytes += part.size();
        }
        std::optional<SurfaceDistance> distortion = m_lods.front().distortion;
        if (distortion && restore.coordinates == Coordinates::exact)
            distortion = SurfaceDistance{0, 0};  // the input itself
        m_restore_record = LodRecord{n, restore.input.face_count(), false, distortion};
        out.vertex_order = std::move(coded.output_order);
        if (restore.cut != nullptr) {
            out.stats.cut_edges = restore.cut->cut_edges;
            out.stats.seam_edges = restore.cut->seam_edges;
            out.stats.flipped_faces = restore.cut->flipped_faces.size();
            out.stats.detached_faces = restore.cut->detached_faces;
            out.stats.loose_faces =
                restore.cut->loose_faces.size() + restore.cut->repeated_faces.size();
        }
        out.stats.stitched_vertices = coded.stitched_vertices;
        out.stats.restore_bytes = m_restore_chunk.size();
        out.stats.stitch_bytes = coded.stitch_bytes;
        out.stats.exact_bytes = coded.exact_bytes;
        return {};
    }

    // Everything the header and the LOD entries say (m_lods[0] is the input, m_lods.back()
    // the base mesh; the stream is coarsest first), but where the records lie.
    Header stream_header(std::span<const std::uint8_t> base_bytes) const {
        Header header;
        header.flags = flags();
        header.bits = m_options.bits;
        for (int k = 0; k < 3; ++k)
            header.min[k] = m_grid.min[k];
        header.step = m_grid.step;
        const LodRecord& full = m_restore_record ? *m_restore_record : m_lods.front();
        header.vertices = full.vertices;
        assert(header.vertices == stream_vertices());
        header.faces = full.faces;
        const std::size_t lod_count = m_lods.size();
        header.lod_count = lod_count + (m_restore_record ? 1 : 0);
        for (std::size_t k = 0; k < lod_count; ++k) {
            const LodRecord& lod = m_lods[lod_count - 1 - k];
            const std::span<const std::uint8_t> payload =
                k == 0 ? base_bytes
                       : std::span<const std::uint8_t>(m_chunks[lod_count - 1 - k].bytes);
            ChunkEntry e;
            e.bytes = payload.size();
            e.vertices = lod.vertices;
            e.faces = lod.faces;
            e.flags = lod.convex ? k_lod_convex : 0;
            if (k > 0 && m_chunks[lod_count - 1 - k].refinement) {
                e.flags |= k_lod_refinement;
                ++header.refinements;
            } else if (k > 0 && m_options.lifting && !m_chunks[lod_count - 1 - k].lifted) {
                e.flags |= k_lod_unlifted;
            }
            e.distortion = lod.distortion;
            e.attribute_bytes =
                k == 0 ? m_base_attribute_bytes : m_chunks[lod_count - 1 - k].attribute_bytes;
            header.chunks.push_back(e);
        }
        if (m_restore_record) {
            ChunkEntry e;
            e.bytes = m_restore_chunk.size();
            e.vertices = m_restore_record->vertices;
            e.faces = m_restore_record->faces;
            e.flags = k_lod_restore;
            e.distortion = m_restore_record->distortion;
            e.attribute_bytes = m_restore_attribute_bytes;
            header.chunks.push_back(e);
        }
        if (m_attributes != nullptr) {
            header.flags |= k_flag_attributes;
            header.attributes.assign(m_attributes->plans.begin(), m_attributes->plans.end());
            header.metadata = m_attributes->input.metadata;
        }
        if (header.chunks[0].distortion)
            header.flags |= k_flag_distortion;
        // The first LOD worth showing (Section 3.1.1): the coarsest whose faces are all convex,
        // or the full mesh when none is (its own faces may be concave).
        header.first_convex_lod = header.lod_count - 1;
        for (std::size_t k = 0; k < lod_count; ++k) {
            if (header.chunks[k].flags & k_lod_convex) {
                header.first_convex_lod = k;
                break;
            }
        }
        return header;
    }

    // Queues the mesh as it is now, as the decoder will output it at this LOD, to be measured
    // against the input (lod_distortion.hpp); take_distortion() collects the figures.
    void measure_distortion() {
        if (!m_distortion)
            return;
        Grid grid = m_grid;
        grid.coarsening = m_options.bits - m_precision;
        m_distortion->add(m_mesh, grid);
    }

    // Every LOD's distortion into its record (they were queued in the order m_lods holds
    // them), and the measurement's memory back.
    void take_distortion() {
        if (!m_distortion)
            return;
        const std::vector<SurfaceDistance> figures = m_distortion->results();
        assert(figures.size() == m_lods.size());
        for (std::size_t k = 0; k < m_lods.size(); ++k)
            m_lods[k].distortion = figures[k];
        m_distortion.reset();
    }

    // Compacts the mesh in the conquest order the last pass over it collected and numbered
    // (m_content.face_order and m_scratch.numbering, from record() or the chunk pass) and
    // remaps every id the encoder keeps across steps.
    void renumber() {
        HalfedgeMesh::Renumbering& map = m_scratch.numbering;
        if (!m_mesh.compact_numbered(m_content.face_order, m_isolated, map))
            return;
        for (Index& d : m_departures)
            d = map.halfedge[d];
        for (Index& v : m_isolated)
            v = map.vertex[v];
        m_renumbered_original.assign(m_mesh.vertex_slots(), k_none);
        m_renumbered_fixed.assign(m_mesh.vertex_slots(), 0);
        if (!m_state.partner.empty())
            m_renumbered_partner.assign(m_mesh.vertex_slots(), k_none);
        if (m_state.quadrics != nullptr)
            m_renumbered_quadrics.assign(m_mesh.vertex_slots(), Quadric{});
        for (Index v = 0; v < map.vertex.size(); ++v) {
            const Index n = map.vertex[v];
            if (n == k_none)
                continue;
            m_renumbered_original[n] = m_original[v];
            m_renumbered_fixed[n] = m_state.fixed[v];
            if (!m_state.partner.empty()) {
                const Index p = m_state.partner[v];
                m_renumbered_partner[n] = p == k_none ? k_none : map.vertex[p];
            }
            if (m_state.quadrics != nullptr)
                m_renumbered_quadrics[n] = m_quadrics[v];
        }
        std::swap(m_original, m_renumbered_original);
        if (m_state.quadrics != nullptr)
            std::swap(m_quadrics, m_renumbered_quadrics);
        std::copy(m_renumbered_fixed.begin(), m_renumbered_fixed.end(), m_state.fixed.begin());
        if (!m_state.partner.empty()) {
            std::copy(m_renumbered_partner.begin(), m_renumbered_partner.end(),
                      m_state.partner.begin());
        }
    }

    // One departure halfedge per connected component: the first halfedge of the component's
    // lowest-numbered input face, which the layout made the face its component starts with
    // (input_order.hpp). The input LOD is convex when every input face is, each tested from
    // its conquest gate (its face_halfedge() in this layout).
    LodRecord input_record(Index input_faces, std::span<const Index> component_starts) {
        LodRecord r{m_mesh.live_vertices(), m_mesh.live_real_faces(), true, std::nullopt};
        for (const Index start : component_starts)
            m_departures.push_back(m_mesh.face_halfedge(start));
        for (Index f = 0; f < input_faces && r.convex; ++f) {
            if (!is_convex_face(m_mesh, m_mesh.face_halfedge(f)))
                r.convex = false;
        }
        measure_distortion();
        return r;
    }

    // Lee's quasi-optimal rule (Section 5.2): coarsen the grid while it is finer than the
    // current LOD deserves.
    bool should_quantize() {
        if (!m_options.adaptive_quantization || m_precision <= k_min_adaptive_bits)
            return false;
        const double side = static_cast<double>(1u << m_precision);
        const double area =
            surface_area_cells(m_mesh, m_departures, m_scratch.conquered, m_scratch.queue) /
            (side * side);
        return lee_quasi_optimal_bits(m_volume, area, m_mesh.live_vertices()) < m_precision;
    }

    StepChunk quantization_step() {
        const std::vector<Index> order =
            refinement_order(m_mesh, m_departures, m_isolated, m_scratch.conquered,
                             m_scratch.vertex_done, m_scratch.queue);
        SymbolWriter writer;
        (void)code_refinement(writer, m_mesh, order);
        StepChunk chunk(m_layout);
        chunk.refinement = true;
        chunk.bytes = writer.encoder().finish();
        chunk.geometry_bits = 8 * chunk.bytes.size();
        --m_precision;
        return chunk;
    }

    // The LOD just made; also renumbers the mesh in conquest order, so the next step's passes
    // walk memory mostly forwards (ids never affect the stream, see halfedge_mesh.hpp).
    LodRecord record() {
        LodRecord r{m_mesh.live_vertices(), m_mesh.live_real_faces(), true, std::nullopt};
        m_content.face_order.clear();
        m_mesh.start_numbering(m_scratch.numbering);
        face_conquest(m_mesh, m_departures, m_scratch.conquered, m_scratch.queue,
                      [&](Index f, Index gate) {
                          m_content.face_order.push_back(f);
                          m_mesh.number_face(gate, m_scratch.numbering);
                          if (r.convex && !m_mesh.is_hole(f) && !is_convex_face(m_mesh, gate))
                              r.convex = false;
                      });
        renumber();
        measure_distortion();
        return r;
    }

    // The same after a coded step, whose chunk pass has already walked the mesh.
    LodRecord record_coded() {
        LodRecord r{m_mesh.live_vertices(), m_mesh.live_real_faces(), m_content.all_convex,
                    std::nullopt};
        renumber();
        measure_distortion();
        return r;
    }

    std::uint16_t flags() const {
        std::uint16_t f = 0;
        if (m_options.connectivity_prediction)
            f |= k_flag_connectivity_prediction;
        if (m_options.curvature_prediction)
            f |= k_flag_curvature_prediction;
        if (m_options.lifting)
            f |= k_flag_lifting;
        if (m_options.adaptive_quantization)
            f |= k_flag_adaptive_quantization;
        if (m_options.exact_positions)
            f |= k_flag_exact_positions;
        if (m_base_coincidences)
            f |= k_flag_base_coincidences;
        return f;
    }

    // Applies the lifting sums the step added (DecimationState::lift_sums), unless that makes
    // the moved vertices' quadrics (the planes of the input faces each stands for,
    // removal_cost.hpp) sum to more than before: lifting pulls a coarse vertex towards its
    // removed neighbours, which on a smooth region brings the coarse surface nearer the input,
    // and near creases and fine detail pushes it off. Then the vertices go back and the LOD
    // says so (k_lod_unlifted). Without the quadrics (plain decimation) every step is lifted.
    // Returns whether the step stays lifted. Work: O(vertex slots + valences of the moved
    // vertices).
    bool lift_step() {
        if (m_state.quadrics == nullptr) {
            apply_lifting_sums(m_mesh, LiftDirection::forward, m_lift_sums, LiftBoundaries::still);
            return true;
        }
        m_lift_moved.clear();
        for (Index v = 0; v < m_lift_sums.size(); ++v) {
            const auto& s = m_lift_sums[v];
            if (s[0] != 0 || s[1] != 0 || s[2] != 0)
                m_lift_moved.push_back({v, m_mesh.position(v)});
        }
        apply_lifting_sums(m_mesh, LiftDirection::forward, m_lift_sums, LiftBoundaries::still);
        double before = 0, after = 0;
        const Quadrics& quadrics = *m_state.quadrics;
        for (const auto& [v, old] : m_lift_moved) {
            const IVec3& now = m_mesh.position(v);
            before += quadrics[v].evaluate({double(old[0]), double(old[1]), double(old[2])});
            after += quadrics[v].evaluate({double(now[0]), double(now[1]), double(now[2])});
        }
        if (after <= before)
            return true;
        for (const auto& [v, old] : m_lift_moved)
            m_mesh.position(v) = old;
        return false;
    }

    StepChunk code_step(const DecimationResult& step) {
        const bool lifted = m_options.lifting && lift_step();
        LodTruth truth{m_state.face_patch, m_state.edge_inserted, m_state.step};
        LodCodingOptions coding;
        coding.curvature_prediction = m_options.curvature_prediction;
        coding.prediction_allowed = m_options.connectivity_prediction;
        coding.boundary_centres = true;
        coding.several_hole_edges = true;
        coding.edge_angles = true;
        coding.chords = m_state.chords;
        StepChunk chunk(m_layout);
        chunk.lifted = lifted;
        // One entry per face and per patch edge (about 6 per patch on triangle meshes), and 6
        // per patch for its residual: reserving generously spares the log's regrowth copies on
        // large meshes; pages reserved but never written are never faulted in.
        chunk.log.reserve(m_mesh.live_real_faces() + 16 * step.patches.size());
        LogWriter writer(chunk.log);
        LodContent& content = m_content;
        (void)code_lod_chunk(writer, m_mesh, m_departures, &truth, coding, step.patches.size(),
                             m_layout, content, m_scratch);
        for (const Index i : content.patch_truth_index) {
            chunk.inserted_vertices.push_back(m_original[step.patches[i].centre]);
        }
        if (m_attributes != nullptr && m_attributes->rows.channels > 0) {
            append_patch_rings(m_mesh, content.patches,
                               std::span<const Index>(m_original.data(), m_original.size()),
                               chunk.rings);
        }
        return chunk;
    }

    HalfedgeMesh m_mesh;
    EncodeOptions m_options;
    Grid m_grid;                                // the input's (full precision)
    std::optional<LodDistortion> m_distortion;  // when measuring
    bool m_last_convex_step_large = false;      // see decimate_all()
    std::vector<Index> m_departures, m_isolated;
    DecimationState m_state;
    std::vector<LodRecord> m_lods;
    std::vector<StepChunk> m_chunks;
    std::optional<LodRecord> m_restore_record;  // with the restore LOD (code_restore())
    std::vector<std::uint8_t> m_restore_chunk;
    int m_precision;
    double m_volume;                // bounding-box volume, the box's longest side taken as 1
    LodContent m_content;           // the last coded chunk's (its buffers are reused)
    LodModels m_layout;             // names models in the logs; never adapted
    LargeVector<Index> m_original;  // input id of every current vertex id (renumber())
    LargeVector<Index> m_renumbered_original;
    LargeVector<std::uint8_t> m_renumbered_fixed;
    LargeVector<Index> m_renumbered_partner;
    LiftSums m_lift_sums;
    std::vector<std::pair<Index, IVec3>> m_lift_moved;  // lift_step()'s
    LodScratch m_scratch;
    Quadrics m_quadrics, m_renumbered_quadrics;  // the error gate's (decimation.hpp)
    bool m_open_gate = false;                    // see set_error_gate()
    std::uint64_t m_restored_vertices = 0;       // see set_restored_vertices()
    std::uint64_t m_chord_vertices = 0;          // EncodeStats::chord_vertices
    std::uint64_t m_ear_vertices = 0;            // EncodeStats::ear_vertices
    bool m_decimated = false;                    // a decimation step has been coded
    bool m_regular_pattern = false;              // the last step removed 2/5 of the live vertices
    const SurfaceAttributes* m_attributes = nullptr;
    std::uint64_t m_base_attribute_bytes = 0, m_restore_attribute_bytes = 0;
    bool m_base_coincidences = false;               // the surface has copies (assemble())
    const SurfaceCut* m_cut = nullptr;              // hold_cut_vertices()'s
    std::vector<std::uint32_t> m_surface_vertices;  // per input vertex: itself and its copies
};

// `mesh` is a 2-manifold surface (the input, or the surface cut from it); `twins` its corner
// twins from validate_mesh_with_twins().
Result<Encoded> encode_surface(const Mesh& mesh, LargeVector<Index>& twins,
                               const EncodeOptions& options, const RestoreSource* restore,
                               const SurfaceAttributes* attributes) {
    const BoundingBox box = bounding_box(mesh.positions);
    const Grid grid = make_grid(box, options.bits);
    // Built in the input's conquest order, so the first LOD's passes walk memory forwards.
    InputOrder order = conquer_input_corners(mesh.face_offsets, twins);
    LargeVector<Index> original;
    const HalfedgeMesh::Layout layout{order.faces, order.gates, &original};
    PMC_TRY_ASSIGN(HalfedgeMesh hm,
                   HalfedgeMesh::build(quantize(mesh.positions, grid), mesh.face_offsets,
                                       mesh.face_indices, {}, twins, &layout));
    LargeVector<Index>().swap(twins);  // the mesh holds its twins now
    LargeVector<Index>().swap(order.faces);
    LargeVector<Index>().swap(order.gates);
    double volume = 1;
    if (!mesh.positions.empty()) {
        // Halved, so that a box wider than the largest double does not overflow.
        const double half_side = grid.step * static_cast<double>(1u << (options.bits - 1));
        for (int a = 0; a < 3; ++a)
            volume *= (box.hi[a] / 2 - box.lo[a] / 2) / half_side;
    }
    Encoder encoder(std::move(hm), mesh, grid, options, volume, order.component_starts,
                    std::move(original));
    encoder.set_attributes(attributes);
    if (restore != nullptr)
        encoder.set_restored_vertices(restore->input.vertex_count());
    if (restore != nullptr && restore->cut != nullptr)
        encoder.hold_cut_vertices(restore->input, *restore->cut);
    encoder.decimate_all();
    encoder.code_logs();
    return encoder.assemble(restore);
}

}  // namespace

Result<Encoded> encode(const Mesh& mesh, const EncodeOptions& options) {
    if (options.bits < k_min_bits || options.bits > k_max_bits) {
        return make_error(ErrorCode::invalid_argument,
                          "quantization bits must be in " + std::to_string(k_min_bits) + ".." +
                              std::to_string(k_max_bits) + ", got " + std::to_string(options.bits));
    }
    PMC_TRY(check_mesh_elements(mesh));
    PMC_TRY_ASSIGN(const AttributeLayout layout, lay_out_attributes(mesh, options));
    const bool carries = !mesh.attributes.empty() || !mesh.metadata.empty();
    const Coordinates coordinates =
        options.exact_positions ? Coordinates::exact : Coordinates::quantized;
    LargeVector<Index> twins;
    if (mesh.line_count() == 0 && mesh.point_indices.empty() && !layout.seams &&
        validate_mesh_with_twins(mesh, twins).ok()) {
        const SurfaceAttributes attributes{mesh, layout.plans,
                                           surface_codes(mesh, layout.plans, mesh, {}, {})};
        const SurfaceAttributes* carried = carries ? &attributes : nullptr;
        if (coordinates == Coordinates::quantized && !layout.needs_restore)
            return encode_surface(mesh, twins, options, nullptr, carried);
        const RestoreSource restore{mesh, mesh, nullptr, coordinates};
        return encode_surface(mesh, twins, options, &restore, carried);
    }
    const SurfaceCut cut = cut_surface(mesh, layout.corner_keys);
    if (Status s = validate_mesh_with_twins(cut.surface, twins); !s.ok()) {
        return make_error(ErrorCode::internal,
                          "the cut left no 2-manifold surface: " + s.error().message);
    }
    const SurfaceAttributes attributes{
        mesh, layout.plans,
        surface_codes(mesh, layout.plans, cut.surface, cut.surface_corners, cut.copy_of)};
    const RestoreSource restore{mesh, cut.surface, &cut, coordinates};
    return encode_surface(cut.surface, twins, options, &restore, carries ? &attributes : nullptr);
}

}  // namespace pmc::codec

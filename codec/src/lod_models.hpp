#pragma once
// The adaptive models of the LOD chunks (lod_chunk.hpp). One set lives through the whole
// stream: it starts fresh before the coarsest chunk and every chunk continues from the state
// the previous (coarser) chunk left it in, so what the models learnt on one LOD is not paid
// for again on the next. Refinement chunks (adaptive_quantization.hpp) have models of their
// own and leave these untouched.
//
// The encoder makes chunks finest first but codes them coarsest first, from a log of each
// chunk's decisions (decision_log.hpp), which names models by their position in this struct.
// Hence the struct is nothing but BitModels.

#include <array>
#include <cstddef>
#include <type_traits>

#include "models.hpp"

namespace pmc::codec {

inline constexpr int k_degree_contexts = 6;      // degree 3, 4, 5, 6, 7, 8+
inline constexpr int k_across_contexts = 3;      // face across the gate: plain, patch, hole/none
inline constexpr int k_prediction_contexts = 3;  // predicted symbol 0, 1, or no prediction
inline constexpr int k_edge_contexts = 8;        // other face's degree 3..9+, or both patches
// An edge's group (lod_chunk.cpp): before format 12 the patch face's degree (3-4, 5-6, 7+),
// from 12 the angle at the patch's centre (eighths of a half turn).
inline constexpr int k_edge_patch_groups = 3;
inline constexpr int k_edge_angle_contexts = 8;
inline constexpr int k_edge_groups = k_edge_angle_contexts;
static_assert(k_edge_patch_groups <= k_edge_groups);
// From format 12 (0 before): the angles of the face across at the edge's ends, summed, in
// sixths of a full turn.
inline constexpr int k_edge_end_contexts = 6;

struct LodModels {
    std::array<BitModel, k_degree_contexts * k_across_contexts * k_prediction_contexts> face{};
    std::array<BitModel,
               k_edge_end_contexts * k_edge_groups * k_edge_contexts * k_prediction_contexts>
        edge{};
    // Whether a patch face with one hole edge lost a boundary vertex (format 10): its context
    // is whether the face is a triangle; from format 11 also a face with several hole edges
    // (context 2), which then says which edge ("is it this one?").
    std::array<BitModel, 3> boundary{};
    std::array<BitModel, 1> boundary_which{};
    // Whether a boundary centre has the residual of the earlier one whose hole edge has its
    // hole edge's positions (a seam pair's second half, lod_chunk.hpp).
    std::array<BitModel, 1> boundary_twin{};
    // Format 13, in a coarse LOD's chunk: per patch face whether its centre was a chord vertex
    // (decimation.hpp; context: an ear, on a hole edge, or not), and for one inside the
    // surface, corner by corner from the gate, whether it is one of the two it joins (context:
    // how many were found before).
    std::array<BitModel, 2> chord{};
    std::array<BitModel, 2> chord_corner{};
    // One model for both tangential components, one for the normal (Section 3.1.4). Measured
    // on the corpus: separate t1/t2 models or per-degree contexts dilute the statistics and
    // cost 0.1-0.6 bpv.
    SignedModel tangential, normal;
};

static_assert(std::is_trivially_copyable_v<LodModels> && std::is_standard_layout_v<LodModels>);
static_assert(sizeof(LodModels) % sizeof(BitModel) == 0 && alignof(LodModels) == alignof(BitModel),
              "LodModels must be an array of BitModels in all but name");
inline constexpr std::size_t k_lod_model_count = sizeof(LodModels) / sizeof(BitModel);
// The decision log names a SignedModel by the position of its first BitModel.
static_assert(offsetof(LodModels, tangential) % sizeof(BitModel) == 0 &&
              offsetof(LodModels, normal) % sizeof(BitModel) == 0);

}  // namespace pmc::codec

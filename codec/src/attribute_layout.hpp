#pragma once
// Where each attribute lives in the stream (format.hpp), and the mesh's attributes back from it.
//
// Progressive attributes are carried by the surface's vertices: every surface vertex has one row
// of codes (attribute_plan.hpp) for all of them, coded with the vertex (attribute_chunk.hpp), so
// every LOD has them. A vertex attribute is the vertex's. A corner or face attribute becomes one by
// cutting the surface where it changes (its seams, surface_cut.hpp's corner keys): each fan of
// faces around a vertex that agree on it gets a vertex of its own, which the restore LOD stitches
// back. Seams are boundaries, which decimation never removes, so they survive every LOD, and the
// faces of a patch agree on the attribute: a coarse LOD's face takes its value from its vertices.
// A corner or face attribute that changes across more than a quarter of the edges (flat-shaded
// normals, one per face) would cut the surface to pieces: it is coded for the full mesh only, in
// the restore LOD, and coarser LODs do not carry it.
//
// The restore LOD's attribute part: for each attribute, in order, a sequence (varint length, then
// attribute_chunk.hpp's sequence; a normal's rows predicted by their face's own normal, the others
// by the row before) of its rows for the faces the surface does not give: all faces
// of a last-LOD-only attribute, the loose and repeated faces of a progressive corner or face
// attribute; none for a vertex attribute. Faces come in one order both sides know: the surface's
// faces in cycle order (face_cycles.hpp, over output numbers), the loose faces, the repeats; a
// face's corners from its lowest output vertex onwards (a loose face's as it is).

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "attribute_chunk.hpp"
#include "attribute_plan.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"
#include "restore_chunk.hpp"

namespace pmc::codec {

struct AttributeLayout {
    std::vector<AttributePlan> plans;  // info.progressive decided
    // One key per input corner for the progressive corner and face attributes (a cut must
    // separate corners whose keys differ); empty when there are none. The edges that exactly two
    // faces share in opposite directions decide `seams` and which attributes are progressive: a
    // 2-manifold input without seams needs no cut, any other input is cut with these keys (its
    // surface may join faces that the input's edges do not).
    std::vector<std::uint32_t> corner_keys;
    bool seams = false;
    bool needs_restore = false;  // a last-LOD-only attribute, or seams
};

// invalid_argument for attribute bits out of range (plan_attributes()).
Result<AttributeLayout> lay_out_attributes(const Mesh& input, const EncodeOptions& options);

// The progressive attributes' channels per surface vertex, and which of them are normals
// (CodeRows::normals).
std::uint32_t surface_channels(std::span<const AttributePlan> plans);
std::vector<NormalChannels> surface_normal_channels(std::span<const AttributePlan> plans);

// The encoder's rows for every surface vertex: `surface_corners` is the input corner of every
// surface corner (empty: the surface is the input), `copy_of` the input vertex of every copy.
CodeRows surface_codes(const Mesh& input, std::span<const AttributePlan> plans, const Mesh& surface,
                       std::span<const std::uint32_t> surface_corners,
                       std::span<const std::uint32_t> copy_of);

// The restore LOD's attribute part. `output_of_input` numbers every input vertex as the output
// does, `output_positions` are the positions the decoder outputs (by input vertex); the faces are
// the cut's (surface_cut.hpp; surface_faces all faces when nothing was cut).
std::vector<std::uint8_t> encode_restore_attributes(
    const Mesh& input, std::span<const AttributePlan> plans,
    std::span<const std::uint32_t> output_of_input, std::span<const Vec3d> output_positions,
    std::span<const std::uint32_t> surface_faces, std::span<const std::uint32_t> loose_faces,
    std::span<const std::pair<std::uint32_t, std::uint32_t>> repeated_faces);

// A LOD before the restore LOD (or a stream without one): `mesh` is the decoded surface, its
// vertices numbered as `decoded`'s rows; gives it the progressive attributes. corrupt_stream on
// codes no attribute can hold.
Status attach_surface_attributes(std::span<const AttributePlan> plans, const CodeRows& decoded,
                                 Mesh& mesh);

// The restore LOD (`restored`: what apply_restore() did): gives the restored `mesh` every
// attribute, from the decoded rows and the chunk's attribute part. corrupt_stream on a malformed
// part.
Status attach_restored_attributes(std::span<const std::uint8_t> part,
                                  std::span<const AttributePlan> plans, const CodeRows& decoded,
                                  const RestoredSurface& restored, Mesh& mesh);

}  // namespace pmc::codec

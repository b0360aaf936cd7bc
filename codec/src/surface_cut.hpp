#pragma once
// Cutting any polygon mesh into a 2-manifold surface the codec decimates, the cutting half of
// Guéziec, Taubin, Lazarus and Horn, "Cutting and stitching: converting sets of polygons to
// manifold surfaces" (IEEE TVCG 2001); restore_chunk.hpp is the stitching half.
//
// - Faces no surface can hold (fewer than 3 vertices, a vertex twice) stay out: loose faces,
//   restored as they are. So do the repeats of a face (the same cycle, either way round,
//   again: a two-sided sheet's back), which would otherwise cut every edge around them: each
//   is restored from the first face with its cycle, which stays in the surface.
// - Faces are oriented consistently where they can be: across every edge that exactly two
//   faces use, breadth first, each component flipping its smaller side; the flipped faces are
//   recorded and restored. A Mobius strip's contradiction is left for the cut.
// - An edge joins its two faces only when exactly two faces use it, in opposite directions.
//   Every other edge (three or more faces, two in the same direction where no flip could
//   help) is cut: each of its faces gets a boundary there.
// - Each vertex becomes one surface vertex per fan of faces joined through its edges: the
//   first fan (in face order) keeps the input vertex's number, every other fan gets a copy,
//   numbered after the input's vertices.
// - Where copies still meet on an edge more than twice or in the same direction (a fan that
//   reaches the same neighbour through two cut edges), the faces beyond the first are detached
//   from all their neighbours and the fans are made again, until the surface is a 2-manifold.
//   Each round detaches at least one face for good, so the loop ends; one round is typical.
//
// The surface keeps every input vertex (a vertex only loose faces, lines or points use is an
// isolated vertex there), so the codec carries every position; copies have their vertex's
// position. Deterministic: depends on the input's order only.
// Work: O(corners log corners) per round; memory: a few indices per corner (the repeat check
// holds a copy of every face).

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "pmc/codec/mesh.hpp"

namespace pmc::codec {

struct SurfaceCut {
    Mesh surface;  // the input's positions, then the copies'; surface faces only, no lines
    // Surface vertex input_vertices + i is a copy of input vertex copy_of[i].
    std::vector<std::uint32_t> copy_of;
    std::vector<std::uint32_t> surface_faces;  // the input face of every surface face
    std::vector<std::uint32_t> flipped_faces;  // surface faces reversed against the input
    std::vector<std::uint32_t> loose_faces;    // input faces left out, in input order
    // (repeat, first): input faces whose cycle the surface face `first` already has.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> repeated_faces;
    // The input corner (index into input.face_indices) of every surface corner.
    std::vector<std::uint32_t> surface_corners;
    std::uint64_t cut_edges = 0;       // input edges whose faces were separated
    std::uint64_t seam_edges = 0;      // of those, the ones cut only for their corner keys
    std::uint64_t detached_faces = 0;  // faces cut from all their neighbours

    std::size_t input_vertex_count() const { return surface.positions.size() - copy_of.size(); }
    // The input vertex that surface vertex s is, or is a copy of.
    std::uint32_t input_vertex(std::uint32_t s) const {
        const std::size_t n = input_vertex_count();
        return s < n ? s : copy_of[s - n];
    }
};

// `input` must pass check_mesh_elements() (validate.hpp). `corner_keys`, when given, holds one
// key per input corner: an edge whose two faces disagree on the key at either end is cut too
// (an attribute seam, attribute_layout.hpp), so every surface vertex has one key.
SurfaceCut cut_surface(const Mesh& input, std::span<const std::uint32_t> corner_keys = {});

}  // namespace pmc::codec

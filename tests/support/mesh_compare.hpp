#pragma once
// The round-trip oracle every suite uses. "Exact" in the sense of the house style: the same
// vertex count, the same polygons as oriented vertex cycles (up to the rotation of each cycle
// and the renumbering of vertices) and every vertex within half a quantization cell of its
// original. Failure messages name the first difference found.

#include <cstdint>
#include <span>

#include <gtest/gtest.h>

#include "pmc/codec/mesh.hpp"

namespace pmc::test {

// Decoded vertex i is original vertex vertex_order[i] (codec::Encoded::vertex_order). Checks
// that vertex_order is a permutation, that the faces of `decoded`, renumbered through it, are
// the faces of `original` as a multiset of oriented cycles, that its lines and points are the
// original's in the original's order, and that every decoded position lies
// within step / 2 of its original on every axis (plus, for rounding, 1e-9 * step and 8 ulps of
// the coordinate: at 24 bits a cell is only a few ulps wide).
::testing::AssertionResult same_mesh_exactly(const Mesh& original, const Mesh& decoded,
                                             std::span<const std::uint32_t> vertex_order,
                                             double step);

// The same check when the vertex order is unknown (a mesh read back from a file): vertices are
// matched by their quantization node round((p - min) / step), min being the corner of the
// original's bounding box and nodes clamped to the grid as the codec does. Fails, saying so,
// when two vertices of either mesh share a cell (the matching would be ambiguous).
::testing::AssertionResult same_mesh_by_position(const Mesh& original, const Mesh& decoded,
                                                 double step);

// pmc::validate_mesh as a GoogleTest assertion; the failure carries the validator's message.
::testing::AssertionResult is_valid_manifold(const Mesh& mesh);

}  // namespace pmc::test

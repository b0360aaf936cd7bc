#pragma once
// The wavelet lifting step of Section 5.1.1 with gamma = 1/2, in integers: every vertex v_j of
// a patch face moves by round(sum of the residuals of its patch faces / (2 |F_j|)), where F_j
// are all the faces around v_j (faces without a removed centre count with r = 0). The encoder
// adds the update after a decimation step; the decoder subtracts the identical integer update
// before inserting the centres, so the transform is exactly invertible. From format 11 the
// encoder may leave a step unlifted (encoder.cpp's lift_step()), and that LOD's flags say so
// (format.hpp's k_lod_unlifted): the decoder then has nothing to subtract.

#include <span>
#include <vector>

#include "halfedge_mesh.hpp"
#include "large_array.hpp"

namespace pmc::codec {

struct PatchResidual {
    Index face;
    IVec3 residual;
    Index hole_edge = k_none;  // a boundary centre's: the face's halfedge on the hole
    // A chord vertex's (decimation.hpp): halfedges of the face whose ends (to()) are the two
    // corners it joins; k_none for a patch's centre. An ear's are its hole edge and the one
    // before it.
    Index chord_a = k_none, chord_b = k_none;
};

enum class LiftDirection { forward, inverse };

// Per-vertex sums of the residuals of the patch faces around each vertex (all zero between
// steps): the lifting's only state.
using LiftSums = LargeVector<std::array<std::int64_t, 3>>;

// Adds every patch's residual to the sum of each vertex of its face; `sums` grows to the
// mesh's vertex slots. Work: O(sum of patch degrees).
void add_lifting_sums(const HalfedgeMesh& mesh, std::span<const PatchResidual> patches,
                      LiftSums& sums);

// Whether boundary vertices move (format 10 on: they do not). A vertex on a hole is either on
// the input's boundary or on a cut (surface_cut.hpp), whose copies of one vertex must keep one
// position in every LOD, or the seam they lie on would open between them; both sides decide
// it on the same mesh (the coarser LOD), so it needs no data.
enum class LiftBoundaries { move, still };

// Moves every vertex with a non-zero sum by round(sum / (2 |F_j|)) (subtracts it for
// `inverse`) and zeroes the sums. Work: O(vertex slots + valences of the moved vertices).
void apply_lifting_sums(HalfedgeMesh& mesh, LiftDirection dir, LiftSums& sums,
                        LiftBoundaries boundaries);

// Both, for the decoder, which learns the patches from the chunk. The encoder adds the sums
// while it decimates, when the border vertices are at hand (decimation.hpp), and only applies
// them. `sums` is all zero between calls.
inline void apply_lifting(HalfedgeMesh& mesh, std::span<const PatchResidual> patches,
                          LiftDirection dir, LiftSums& sums, LiftBoundaries boundaries) {
    add_lifting_sums(mesh, patches, sums);
    apply_lifting_sums(mesh, dir, sums, boundaries);
}

}  // namespace pmc::codec

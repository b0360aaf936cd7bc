#pragma once
// The wavelet lifting step of Section 5.1.1 with gamma = 1/2, in integers: every vertex v_j of
// a patch face moves by round(sum of the residuals of its patch faces / (2 |F_j|)), where F_j
// are all the faces around v_j (faces without a removed centre count with r = 0). The encoder
// adds the update after a decimation step; the decoder subtracts the identical integer update
// before inserting the centres, so the transform is exactly invertible.

#include <span>
#include <vector>

#include "halfedge_mesh.hpp"
#include "large_array.hpp"

namespace pmc::codec {

struct PatchResidual {
    Index face;
    IVec3 residual;
};

enum class LiftDirection { forward, inverse };

// `scratch` is per-vertex memory reused across calls (all zero between calls).
// Work: O(vertex slots + sum of patch degrees + valences of the patch vertices).
void apply_lifting(HalfedgeMesh& mesh, std::span<const PatchResidual> patches, LiftDirection dir,
                   LargeVector<std::array<std::int64_t, 3>>& scratch);

}  // namespace pmc::codec

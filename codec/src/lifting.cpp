#include "lifting.hpp"

#include <algorithm>

#include "geometry.hpp"

namespace pmc::codec {

void add_lifting_sums(const HalfedgeMesh& mesh, std::span<const PatchResidual> patches,
                      LiftSums& sums) {
    if (sums.size() < mesh.vertex_slots())
        sums.resize(mesh.vertex_slots(), {0, 0, 0});
    for (const PatchResidual& p : patches) {
        const Index h0 = mesh.face_halfedge(p.face);
        Index h = h0;
        do {
            auto& acc = sums[mesh.to(h)];
            for (int k = 0; k < 3; ++k)
                acc[k] += p.residual[k];
            h = mesh.next(h);
        } while (h != h0);
    }
}

void apply_lifting_sums(HalfedgeMesh& mesh, LiftDirection dir, LiftSums& sums,
                        LiftBoundaries boundaries) {
    // Each vertex's update depends only on its own sum and valence, so the order of updates
    // does not matter: they are applied in id order, which walks the vertex rings (for the
    // valence) mostly forwards in memory -- in the order the patches listed them, the ring
    // walks were the largest cost of the lifting. A zero sum moves nothing and is skipped.
    const Index slots = std::min<Index>(mesh.vertex_slots(), static_cast<Index>(sums.size()));
    for (Index v = 0; v < slots; ++v) {
        auto& acc = sums[v];
        if (acc[0] == 0 && acc[1] == 0 && acc[2] == 0)
            continue;
        std::int64_t faces = 0;
        bool boundary = false;
        const Index h0 = mesh.vertex_halfedge(v);
        if (h0 == k_none) {  // only patch corners get sums, and they have faces
            acc = {0, 0, 0};
            continue;
        }
        Index h = h0;
        do {
            ++faces;
            boundary = boundary || mesh.is_hole(mesh.face(h));
            h = mesh.rotate(h);
        } while (h != h0);
        if (boundary && boundaries == LiftBoundaries::still) {
            acc = {0, 0, 0};
            continue;
        }
        IVec3& p = mesh.position(v);
        for (int k = 0; k < 3; ++k) {
            const std::int64_t delta = div_round(acc[k], 2 * faces);
            p[k] = static_cast<std::int32_t>(dir == LiftDirection::forward ? p[k] + delta
                                                                           : p[k] - delta);
        }
        acc = {0, 0, 0};
    }
}

}  // namespace pmc::codec

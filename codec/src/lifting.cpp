#include "lifting.hpp"

#include "geometry.hpp"

namespace pmc::codec {

void apply_lifting(HalfedgeMesh& mesh, std::span<const PatchResidual> patches, LiftDirection dir,
                   LargeVector<std::array<std::int64_t, 3>>& scratch, LargeVector<Index>& touched) {
    if (scratch.size() < mesh.vertex_slots())
        scratch.resize(mesh.vertex_slots(), {0, 0, 0});
    touched.clear();
    for (const PatchResidual& p : patches) {
        const Index h0 = mesh.face_halfedge(p.face);
        Index h = h0;
        do {
            const Index v = mesh.to(h);
            auto& acc = scratch[v];
            if (acc[0] == 0 && acc[1] == 0 && acc[2] == 0)
                touched.push_back(v);
            for (int k = 0; k < 3; ++k)
                acc[k] += p.residual[k];
            h = mesh.next(h);
        } while (h != h0);
    }
    // A vertex whose sum passed through zero is listed twice: the first visit applies the
    // update and clears the accumulator, the second sees zero and skips. A zero sum moves
    // nothing, so skipping it is exact.
    for (const Index v : touched) {
        auto& acc = scratch[v];
        if (acc[0] == 0 && acc[1] == 0 && acc[2] == 0)
            continue;
        const std::int64_t faces = mesh.vertex_valence(v);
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

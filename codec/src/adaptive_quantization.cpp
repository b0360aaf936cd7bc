#include "adaptive_quantization.hpp"

#include <array>
#include <cmath>
#include <cstdlib>

#include "face_conquest.hpp"
#include "geometry.hpp"
#include "lod_chunk.hpp"
#include "symbol_io.hpp"

namespace pmc::codec {

int lee_quasi_optimal_bits(double volume, double area, std::uint64_t vertices) {
    constexpr double k_mu = -1.248, k_beta = -0.954;
    if (!(volume > 0) || !(area > 0) || vertices == 0)
        return 1 << 20;
    const double k_g = volume / (area * static_cast<double>(vertices));
    // Encoder only: libm log is fine here, the decoder never evaluates the rule.
    return static_cast<int>(std::lround(k_mu * std::log(k_g) - k_beta));
}

double surface_area_cells(const HalfedgeMesh& mesh, std::span<const Index> departures,
                          StampSet& conquered, LargeVector<Index>& queue) {
    double area = 0;
    face_conquest(mesh, departures, conquered, queue, [&](Index f, Index gate) {
        if (!mesh.is_hole(f))
            area += face_area(mesh, gate);
    });
    return area;
}

std::vector<Index> refinement_order(const HalfedgeMesh& mesh, std::span<const Index> departures,
                                    std::span<const Index> isolated, StampSet& conquered,
                                    StampSet& seen, LargeVector<Index>& queue) {
    std::vector<Index> order;
    order.reserve(mesh.live_vertices());
    seen.reset(mesh.vertex_slots());
    face_conquest(mesh, departures, conquered, queue, [&](Index, Index gate) {
        Index h = gate;
        do {
            const Index v = mesh.from(h);
            if (!seen.contains(v)) {
                seen.insert(v);
                order.push_back(v);
            }
            h = mesh.next(h);
        } while (h != gate);
    });
    order.insert(order.end(), isolated.begin(), isolated.end());
    return order;
}

template <typename Io>
Status code_refinement(Io& io, HalfedgeMesh& mesh, std::span<const Index> order) {
    std::array<BitModel, 3> models{};
    for (const Index v : order) {
        IVec3& p = mesh.position(v);
        for (int k = 0; k < 3; ++k) {
            int bit = 0;
            if constexpr (!Io::k_decoding)
                bit = p[k] & 1;
            if (!io.bit(models[k], bit)) {
                return make_error(ErrorCode::corrupt_stream,
                                  "corrupt refinement chunk: bits run past the chunk");
            }
            if constexpr (Io::k_decoding) {
                const std::int64_t fine = 2 * static_cast<std::int64_t>(p[k]) + bit;
                if (std::abs(fine) > k_max_coordinate) {
                    return make_error(ErrorCode::corrupt_stream,
                                      "corrupt refinement chunk: position out of range");
                }
                p[k] = static_cast<std::int32_t>(fine);
            } else {
                p[k] >>= 1;  // floor, also for negative (lifted) coordinates
            }
        }
    }
    return {};
}

template Status code_refinement<SymbolWriter>(SymbolWriter&, HalfedgeMesh&, std::span<const Index>);
template Status code_refinement<SymbolReader>(SymbolReader&, HalfedgeMesh&, std::span<const Index>);

}  // namespace pmc::codec

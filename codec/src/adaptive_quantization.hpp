#pragma once
// Adaptive quantization (Section 5.2, after Lee et al.): between decimation steps the encoder
// may instead drop one bit of precision from every coordinate, when Lee's quasi-optimal rule
//   q_G(K_G) = round(mu * ln(K_G) - beta),  mu = -1.248, beta = -0.954,
//   K_G = bounding-box volume / (surface area * vertex count)   (box normalised to side 1)
// says fewer bits suit the current LOD. Such a LOD's chunk is the refinement: one bit per
// coordinate of every vertex (x_fine = 2 x_coarse + bit), vertices in a topological order both
// sides derive: first visit along the face conquest, then the vertices no face uses.

#include <cstdint>
#include <span>
#include <vector>

#include "halfedge_mesh.hpp"
#include "pmc/codec/status.hpp"
#include "stamp_set.hpp"

namespace pmc::codec {

inline constexpr int k_min_adaptive_bits = 4;  // never coarsen the grid below this

// Lee's rule; `volume` and `area` in units of the full grid's side (so volume <= 1). Returns a
// large value when the rule does not apply (flat box, no area).
int lee_quasi_optimal_bits(double volume, double area, std::uint64_t vertices);

// Total face area (real faces) in grid cells squared, O(live faces).
double surface_area_cells(const HalfedgeMesh& mesh, std::span<const Index> departures,
                          StampSet& conquered, LargeVector<Index>& queue);

// Vertex order of a refinement chunk.
std::vector<Index> refinement_order(const HalfedgeMesh& mesh, std::span<const Index> departures,
                                    std::span<const Index> isolated, StampSet& conquered,
                                    StampSet& seen, LargeVector<Index>& queue);

class SymbolWriter;
class SymbolReader;

// Encoder: codes each coordinate's lowest bit and halves the coordinates (floor).
// Decoder: reads the bits and doubles the coordinates back. Fails on corrupt input.
template <typename Io>
Status code_refinement(Io& io, HalfedgeMesh& mesh, std::span<const Index> order);

extern template Status code_refinement<SymbolWriter>(SymbolWriter&, HalfedgeMesh&,
                                                     std::span<const Index>);
extern template Status code_refinement<SymbolReader>(SymbolReader&, HalfedgeMesh&,
                                                     std::span<const Index>);

}  // namespace pmc::codec

#pragma once
// The edge conquest of Section 3.1.3: an edge FIFO from the departure halfedges. When an edge
// is conquered, the edges around its endpoints that were not yet expanded are queued, in
// counter-clockwise order around each endpoint starting after the conquered edge (tail vertex
// first, then head vertex). Encoder and decoder run it on the same mesh, so the edge order
// depends only on the connectivity.

#include <cstdint>
#include <span>
#include <vector>

#include "halfedge_mesh.hpp"

namespace pmc::codec {

// Calls visit(h) once per edge reachable from the departures (h is the halfedge the edge was
// reached by). Scratch vectors are resized here. Work: O(halfedges).
template <typename Visit>
void edge_conquest(const HalfedgeMesh& mesh, std::span<const Index> departures,
                   std::vector<std::uint8_t>& edge_done, std::vector<std::uint8_t>& vertex_done,
                   std::vector<Index>& queue, Visit&& visit) {
    edge_done.assign(mesh.halfedge_slots() / 2, 0);
    vertex_done.assign(mesh.vertex_slots(), 0);
    auto expand = [&](Index out) {  // `out` leaves the vertex to expand
        const Index v = mesh.from(out);
        if (vertex_done[v])
            return;
        vertex_done[v] = 1;
        for (Index h = mesh.rotate(out); h != out; h = mesh.rotate(h)) {
            if (!edge_done[h >> 1])
                queue.push_back(h);
        }
    };
    for (const Index departure : departures) {
        if (edge_done[departure >> 1])
            continue;
        queue.clear();
        queue.push_back(departure);
        for (std::size_t head = 0; head < queue.size(); ++head) {
            const Index h = queue[head];
            if (edge_done[h >> 1])
                continue;
            edge_done[h >> 1] = 1;
            visit(h);
            expand(h);
            expand(mesh.twin(h));
        }
    }
}

}  // namespace pmc::codec

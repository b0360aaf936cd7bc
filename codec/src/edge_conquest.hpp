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
#include "large_array.hpp"
#include "stamp_set.hpp"

namespace pmc::codec {

// Calls visit(h) once per edge reachable from the departures (h is the halfedge the edge was
// reached by). The scratch sets are reset here. Work: O(live halfedges).
template <typename Visit>
void edge_conquest(const HalfedgeMesh& mesh, std::span<const Index> departures, StampSet& edge_done,
                   StampSet& vertex_done, LargeVector<Index>& queue, Visit&& visit) {
    edge_done.reset(mesh.halfedge_slots() / 2);
    vertex_done.reset(mesh.vertex_slots());
    auto expand = [&](Index out) {  // `out` leaves the vertex to expand
        const Index v = mesh.from(out);
        if (vertex_done.contains(v)) {
            return;
        }
        vertex_done.insert(v);
        for (Index h = mesh.rotate(out); h != out; h = mesh.rotate(h)) {
            if (!edge_done.contains(h >> 1)) {
                queue.push_back(h);
            }
        }
    };
    for (const Index departure : departures) {
        if (edge_done.contains(departure >> 1)) {
            continue;
        }
        queue.clear();
        queue.push_back(departure);
        for (std::size_t head = 0; head < queue.size(); ++head) {
            const Index h = queue[head];
            if (edge_done.contains(h >> 1)) {
                continue;
            }
            edge_done.insert(h >> 1);
            visit(h);
            expand(h);
            expand(mesh.twin(h));
        }
    }
}

}  // namespace pmc::codec

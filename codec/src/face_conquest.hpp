#pragma once
// The patch (face) conquest of Section 3.1.2: a gate FIFO from one fixed departure halfedge per
// connected component, components in their fixed order. A gate is a halfedge of the face it
// leads into; when a face is conquered, the gates to its unconquered neighbours are queued in
// counter-clockwise order (next()) starting after the gate it was entered by.
// The encoder and the decoder run exactly this traversal on the same mesh, so the order of
// visits, and with it the order of the symbols, depends only on the connectivity. Hole faces
// are visited too (they carry no symbol).

#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "halfedge_mesh.hpp"
#include "large_array.hpp"
#include "stamp_set.hpp"

namespace pmc::codec {

// Conquers the component of `departure`: calls visit(face, gate) -- or visit(face, gate,
// degree) when Visit takes the face degree, counted on the walk that queues the gates -- once
// per face reachable from it that `conquered` does not hold yet, and adds those faces to
// `conquered` (visit may read it; the gates of a face are queued before it is visited, which
// changes nothing visit can see). Work: O(halfedges of the component).
template <typename Visit>
void conquer_component(const HalfedgeMesh& mesh, Index departure, StampSet& conquered,
                       LargeVector<Index>& queue, Visit&& visit) {
    queue.clear();
    queue.push_back(departure);
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const Index gate = queue[head];
        const Index f = mesh.face(gate);
        if (conquered.contains(f)) {
            continue;
        }
        conquered.insert(f);
        std::uint32_t degree = 1;
        for (Index h = mesh.next(gate); h != gate; h = mesh.next(h)) {
            ++degree;
            const Index t = mesh.twin(h);
            if (!conquered.contains(mesh.face(t))) {
                queue.push_back(t);
            }
        }
        if constexpr (std::is_invocable_v<Visit&, Index, Index, std::uint32_t>) {
            visit(f, gate, degree);
        } else {
            visit(f, gate);
        }
    }
}

// The whole conquest: every component from its departure, in order (`conquered` is reset
// here). Work: O(live halfedges).
template <typename Visit>
void face_conquest(const HalfedgeMesh& mesh, std::span<const Index> departures, StampSet& conquered,
                   LargeVector<Index>& queue, Visit&& visit) {
    conquered.reset(mesh.face_slots());
    for (const Index departure : departures) {
        if (!conquered.contains(mesh.face(departure)))
            conquer_component(mesh, departure, conquered, queue, visit);
    }
}

}  // namespace pmc::codec

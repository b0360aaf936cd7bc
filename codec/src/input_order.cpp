#include "input_order.hpp"

#include "corner_twins.hpp"
#include "stamp_set.hpp"

namespace pmc::codec {

namespace {
constexpr std::size_t k_prefetch = 16;  // gates ahead
}  // namespace

InputOrder conquer_input_corners(std::span<const std::uint32_t> face_offsets,
                                 std::span<const std::uint32_t> twins) {
    InputOrder order;
    const Index face_count = face_offsets.empty() ? 0 : static_cast<Index>(face_offsets.size() - 1);
    LargeVector<Index> corner_face(twins.size());
    for (Index f = 0; f < face_count; ++f) {
        for (std::uint32_t c = face_offsets[f]; c < face_offsets[f + 1]; ++c)
            corner_face[c] = f;
    }
    order.faces.reserve(face_count);
    order.gates.reserve(face_count);
    StampSet conquered;
    conquered.reset(face_count);
    LargeVector<Index> queue;
    for (Index first = 0; first < face_count; ++first) {
        if (conquered.contains(first))
            continue;
        order.component_starts.push_back(static_cast<Index>(order.faces.size()));
        queue.clear();
        queue.push_back(face_offsets[first]);
        for (std::size_t head = 0; head < queue.size(); ++head) {
            if (head + k_prefetch < queue.size()) {
                // The FIFO says which gates come next; their faces lie anywhere in the input,
                // so the lines they need are fetched while this face is handled.
                const Index ahead = queue[head + k_prefetch];
                __builtin_prefetch(&corner_face[ahead]);
                __builtin_prefetch(&twins[ahead]);
            }
            const Index gate = queue[head];
            const Index f = corner_face[gate];
            if (conquered.contains(f))
                continue;
            conquered.insert(f);
            order.faces.push_back(f);
            order.gates.push_back(gate);
            const std::uint32_t begin = face_offsets[f], end = face_offsets[f + 1];
            for (std::uint32_t c = gate + 1 == end ? begin : gate + 1; c != gate;
                 c = c + 1 == end ? begin : c + 1) {
                const std::uint32_t t = twins[c];
                if (t != k_no_twin && !conquered.contains(corner_face[t]))
                    queue.push_back(t);
            }
        }
    }
    return order;
}

}  // namespace pmc::codec

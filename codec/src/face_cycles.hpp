#pragma once
// A face's vertex cycle up to rotation and orientation, compared without copying it: read from
// its lowest vertex, in the direction whose second vertex is lower. Two faces are repeats of
// each other (the same polygon, either way round) exactly when their readings are equal. The
// cut (surface_cut.hpp) finds repeated faces with it, and the restore LOD
// (restore_chunk.hpp) orders the surface's faces by it, on both sides of the stream alike.

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "pmc/codec/mesh.hpp"

namespace pmc::codec {

struct CycleReading {
    std::uint32_t start = 0;  // position of the lowest vertex
    bool backwards = false;   // read against the face's own order
};

inline CycleReading unoriented_reading(std::span<const std::uint32_t> face) {
    CycleReading r;
    if (face.empty())
        return r;
    const std::size_t d = face.size();
    r.start = static_cast<std::uint32_t>(std::min_element(face.begin(), face.end()) - face.begin());
    r.backwards = face[(r.start + d - 1) % d] < face[(r.start + 1) % d];
    return r;
}

// The i-th vertex of the reading.
inline std::uint32_t read_cycle(std::span<const std::uint32_t> face, CycleReading r,
                                std::size_t i) {
    const std::size_t d = face.size();
    return face[r.backwards ? (r.start + d - i % d) % d : (r.start + i) % d];
}

// Lexicographic order of the readings (a shorter reading that is a prefix comes first).
inline int compare_cycles(std::span<const std::uint32_t> a, CycleReading ra,
                          std::span<const std::uint32_t> b, CycleReading rb) {
    const std::size_t n = std::min(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t x = read_cycle(a, ra, i), y = read_cycle(b, rb, i);
        if (x != y)
            return x < y ? -1 : 1;
    }
    return a.size() == b.size() ? 0 : (a.size() < b.size() ? -1 : 1);
}

// `faces` (indices of `mesh`'s faces) sorted by their readings, equal readings by index.
inline void sort_by_cycle(const Mesh& mesh, std::vector<std::uint32_t>& faces) {
    std::vector<CycleReading> reading(mesh.face_count());
    for (const std::uint32_t f : faces)
        reading[f] = unoriented_reading(mesh.face(f));
    std::sort(faces.begin(), faces.end(), [&](std::uint32_t a, std::uint32_t b) {
        const int c = compare_cycles(mesh.face(a), reading[a], mesh.face(b), reading[b]);
        return c != 0 ? c < 0 : a < b;
    });
}

}  // namespace pmc::codec

#include "polygon_edge_cost.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pmc::cli {

namespace {

std::uint64_t undirected_edge_key(std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
}

// Undirected edges used by exactly two faces. Sorting the keys (rather than hashing) keeps the
// memory at one word per face corner and the time predictable on million-face meshes.
std::uint64_t count_interior_edges(const Mesh& mesh) {
    std::vector<std::uint64_t> keys;
    keys.reserve(mesh.face_indices.size());
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        for (std::size_t k = 0; k < face.size(); ++k)
            keys.push_back(undirected_edge_key(face[k], face[(k + 1) % face.size()]));
    }
    std::sort(keys.begin(), keys.end());
    std::uint64_t interior = 0;
    for (std::size_t run_begin = 0; run_begin < keys.size();) {
        std::size_t run_end = run_begin + 1;
        while (run_end < keys.size() && keys[run_end] == keys[run_begin])
            ++run_end;
        if (run_end - run_begin == 2)
            ++interior;
        run_begin = run_end;
    }
    return interior;
}

}  // namespace

AddedEdgeFlags fan_triangulation_edge_flags(const Mesh& mesh) {
    AddedEdgeFlags flags;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const std::size_t degree = mesh.face_degree(f);
        if (degree > 3)
            flags.added_edges += degree - 3;
    }
    flags.interior_edges = count_interior_edges(mesh) + flags.added_edges;
    return flags;
}

double boolean_sequence_entropy_bits(std::uint64_t ones, std::uint64_t total) {
    assert(ones <= total);
    if (ones == 0 || ones == total)
        return 0.0;
    const double n = static_cast<double>(total);
    const double set = static_cast<double>(ones);
    const double clear = n - set;
    return -set * std::log2(set / n) - clear * std::log2(clear / n);
}

std::uint64_t added_edge_flag_bytes(const AddedEdgeFlags& flags) {
    const double bits = boolean_sequence_entropy_bits(flags.added_edges, flags.interior_edges);
    return static_cast<std::uint64_t>(std::ceil(bits / 8.0));
}

}  // namespace pmc::cli

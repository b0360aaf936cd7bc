// The viewer's decoder: pmc::codec::decode() (the codec's own sources, compiled to WebAssembly
// by wasm/CMakeLists.txt) behind a C interface that JavaScript can call. One result is kept at
// a time; pointers returned below stay valid until the next pmc_decode() call.
//
// JavaScript copies a prefix into memory from pmc_buffer(), calls pmc_decode() (the codec's
// decode alone, so its time compares with the native decoder's) and pmc_triangulate(), then
// reads the positions (3 floats per vertex) and triangles (3 indices each) out of the module's
// memory. The triangles are pmc::codec::triangulate(Triangulation::surface): the split the
// encoder measures each LOD's distortion on, so the error the viewer shows is that of what it
// draws.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "pmc/codec/codec.hpp"
#include "pmc/codec/triangulate.hpp"

namespace {

struct LastDecode {
    std::vector<std::uint8_t> input;
    pmc::Mesh mesh;
    std::vector<float> positions;
    std::vector<std::uint32_t> triangles;
    std::uint32_t lod = 0, lod_count = 0;
    std::uint64_t vertices = 0, faces = 0;
    std::string error;
};

LastDecode& last() {
    static LastDecode state;
    return state;
}

}  // namespace

extern "C" {

// A buffer of `size` bytes for the next prefix (reused between calls).
std::uint8_t* pmc_buffer(std::uint32_t size) {
    last().input.resize(size);
    return last().input.data();
}

// Decodes the finest LOD, up to max_lod, that the buffer's first `size` bytes hold. Returns 0 on
// success, else 1 + the pmc::ErrorCode; pmc_error() then holds the message.
int pmc_decode(std::uint32_t size, std::uint32_t max_lod) {
    LastDecode& state = last();
    if (size > state.input.size()) {
        state.error = "pmc_decode: size exceeds the buffer";
        return 1 + static_cast<int>(pmc::ErrorCode::invalid_argument);
    }
    pmc::codec::DecodeLimits limits;
    limits.max_lod = max_lod;
    auto decoded = pmc::codec::decode({state.input.data(), size}, limits);
    if (!decoded.ok()) {
        state.error = decoded.error().message;
        return 1 + static_cast<int>(decoded.error().code);
    }
    state.mesh = std::move(decoded->mesh);
    state.positions.clear();
    state.triangles.clear();
    state.lod = decoded->lod;
    state.lod_count = decoded->lod_count;
    state.vertices = state.mesh.vertex_count();
    state.faces = state.mesh.face_count();
    state.error.clear();
    return 0;
}

// The last decoded mesh as float positions and surface-following triangles.
void pmc_triangulate() {
    LastDecode& state = last();
    const pmc::Mesh& mesh = state.mesh;
    state.positions.resize(3 * mesh.vertex_count());
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        for (std::size_t axis = 0; axis < 3; ++axis) {
            state.positions[3 * v + axis] = static_cast<float>(mesh.positions[v][axis]);
        }
    }
    bool all_triangles = true;  // then there is nothing to split
    for (std::size_t f = 0; f < mesh.face_count() && all_triangles; ++f)
        all_triangles = mesh.face_degree(f) == 3;
    if (all_triangles) {
        state.triangles = mesh.face_indices;
        return;
    }
    state.triangles =
        pmc::codec::triangulate(mesh, pmc::codec::Triangulation::surface).face_indices;
}

const char* pmc_error() {
    return last().error.c_str();
}
std::uint32_t pmc_lod() {
    return last().lod;
}
std::uint32_t pmc_lod_count() {
    return last().lod_count;
}
double pmc_vertex_count() {
    return static_cast<double>(last().vertices);
}
double pmc_face_count() {
    return static_cast<double>(last().faces);
}
const float* pmc_positions() {
    return last().positions.data();
}
std::uint32_t pmc_triangle_count() {
    return static_cast<std::uint32_t>(last().triangles.size() / 3);
}
const std::uint32_t* pmc_triangles() {
    return last().triangles.data();
}

}  // extern "C"

// libFuzzer target: encode then decode, which must restore the mesh exactly (same polygons as
// oriented cycles, every vertex within half a cell) whenever the encoder accepts it, and every
// LOD prefix must decode to a valid mesh. The input:
//   byte 0     quantization bits: 4 + byte % 21
//   byte 1     bit 0 lifting, 1 curvature prediction, 2 connectivity prediction, 3 adaptive
//              quantization, 4 exact positions; bit 7 picks the mesh source:
//     clear:   bytes 2.. are an OFF file (mutations explore what the reader and the encoder take)
//     set:     byte 2 a synthetic family (from 128: an odd mesh, synthetic.hpp), bytes 3-4 its
//              size, bytes 5.. move its vertices (three bytes a vertex): fixed connectivity
//              with hostile geometry (coincident points, flat or needle faces)
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"

namespace {

namespace synthetic = pmc::io::synthetic;

constexpr std::size_t k_max_vertices = 4096;  // keeps one run short

pmc::Mesh family(std::uint8_t which, int a, int b) {
    if (which >= 128) {  // the meshes that are not surfaces: the cut and the restore LOD
        static const std::vector<synthetic::NamedMesh> odd = synthetic::odd_meshes();
        return odd[static_cast<std::size_t>(a) % odd.size()].mesh;
    }
    switch (which % 12) {
        case 0:
            return synthetic::quad_grid(1 + a % 12, 1 + b % 12);
        case 1:
            return synthetic::quad_torus(3 + a % 12, 3 + b % 12);
        case 2:
            return synthetic::triangle_sphere(a % 3);
        case 3:
            return synthetic::hexagon_patch(a % 5);
        case 4:
            return synthetic::mixed_degree_surface(12 + a % 8);
        case 5:
            return synthetic::high_valence_fan(3 + a % 60);
        case 6:
            return synthetic::large_polygon_prism(3 + a % 60);
        case 7:
            return synthetic::grid_with_holes(9 + a % 12, b % 4);
        case 8:
            return synthetic::several_components();
        case 9:
            return synthetic::with_unused_vertices(synthetic::tetrahedron(), a % 8);
        case 10:
            return synthetic::single_polygon(3 + a % 40);
        default:
            return synthetic::bumpy_sphere(a % 3, static_cast<std::uint32_t>(b));
    }
}

std::optional<pmc::Mesh> mesh_of(std::span<const std::uint8_t> input, bool structured) {
    if (!structured) {
        const std::string_view text(reinterpret_cast<const char*>(input.data()), input.size());
        auto parsed = pmc::io::parse_mesh(text, pmc::io::MeshFormat::off, "fuzz");
        if (!parsed.ok())
            return std::nullopt;
        return std::move(parsed).value();
    }
    if (input.size() < 3)
        return std::nullopt;
    pmc::Mesh mesh = family(input[0], input[1], input[2]);
    const std::span<const std::uint8_t> moves = input.subspan(3);
    for (std::size_t i = 0; i + 3 <= moves.size() && i / 3 < mesh.vertex_count(); i += 3) {
        pmc::Vec3d& p = mesh.positions[i / 3];
        for (int axis = 0; axis < 3; ++axis) {
            const std::uint8_t move = moves[i + static_cast<std::size_t>(axis)];
            // 0 collapses the coordinate to zero, 255 to the first vertex's; the rest nudge it.
            p[axis] = move == 0     ? 0.0
                      : move == 255 ? mesh.positions[0][axis]
                                    : p[axis] + (move - 128) / 64.0;
        }
    }
    return mesh;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 2)
        return 0;
    pmc::codec::EncodeOptions options;
    options.bits = pmc::codec::k_min_bits + data[0] % 21;
    options.lifting = (data[1] & 1) != 0;
    options.curvature_prediction = (data[1] & 2) != 0;
    options.connectivity_prediction = (data[1] & 4) != 0;
    options.adaptive_quantization = (data[1] & 8) != 0;
    options.exact_positions = (data[1] & 16) != 0;
    const std::optional<pmc::Mesh> mesh =
        mesh_of(std::span(data + 2, size - 2), (data[1] & 0x80) != 0);
    if (!mesh || mesh->vertex_count() > k_max_vertices)
        return 0;
    const bool valid = pmc::check_mesh_elements(*mesh).ok();
    const auto encoded = pmc::codec::encode(*mesh, options);
    pmc::fuzz::check(encoded.ok() == valid, "the encoder takes every mesh whose indices hold");
    if (!encoded.ok())
        return 0;
    const auto decoded = pmc::codec::decode(encoded->bytes);
    pmc::fuzz::check(decoded.ok(), "the encoder's stream decodes");
    pmc::fuzz::check(decoded->complete, "the whole stream decodes to the full mesh");
    pmc::fuzz::check_round_trip(*mesh, *encoded, decoded->mesh);
    for (const pmc::codec::LodInfo& lod : encoded->info.lods) {
        const auto prefix = pmc::codec::decode(std::span(encoded->bytes).first(lod.byte_end));
        pmc::fuzz::check(prefix.ok(), "every LOD prefix decodes");
        pmc::fuzz::check_decoded(*prefix);
    }
    pmc::codec::release_cached_memory();
    return 0;
}

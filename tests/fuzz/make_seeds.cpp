// pmc_fuzz_seeds DIR: writes the seed corpora of the fuzz targets into DIR/<target>/, made by
// this build's own encoder and writers from the synthetic families, so that they follow the
// stream format whenever it changes (deploy/run-fuzzers.sh runs this before every fuzz run).
//   decode/            streams of small meshes under several options
//   inspect/           their headers (and the first bytes after)
//   mesh_readers/      the same meshes as OFF, OBJ and PLY (ascii and both binary encodings)
//   roundtrip/         fuzz_roundtrip inputs: option bytes then an OFF file, or a family
// tests/fuzz/corpus/ holds the hand-written seeds that are kept in the repository.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "pmc/codec/codec.hpp"
#include "pmc/io/file.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"

namespace {

namespace fs = std::filesystem;
namespace synthetic = pmc::io::synthetic;

constexpr std::size_t k_max_seed_vertices = 1500;  // small seeds keep the fuzzers fast

bool write(const fs::path& path, std::string_view bytes) {
    const pmc::Status written = pmc::io::write_file_atomically(path, bytes);
    if (!written.ok())
        std::fprintf(stderr, "pmc_fuzz_seeds: %s\n", written.error().message.c_str());
    return written.ok();
}

std::string_view as_text(const std::vector<std::uint8_t>& bytes) {
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

std::vector<synthetic::NamedMesh> seed_meshes() {
    std::vector<synthetic::NamedMesh> meshes;
    for (synthetic::NamedMesh& m : synthetic::test_families()) {
        if (m.mesh.vertex_count() <= k_max_seed_vertices)
            meshes.push_back(std::move(m));
    }
    for (synthetic::NamedMesh& m : synthetic::odd_meshes()) {
        if (m.mesh.vertex_count() <= k_max_seed_vertices)
            meshes.push_back(std::move(m));
    }
    for (synthetic::NamedMesh& m : synthetic::attribute_meshes()) {
        if (m.mesh.vertex_count() <= k_max_seed_vertices)
            meshes.push_back(std::move(m));
    }
    pmc::Mesh point;
    point.positions = {{1.5, -2, 0}};
    meshes.push_back({"single_vertex", point});
    pmc::Mesh collapsed = synthetic::tetrahedron();
    for (pmc::Vec3d& p : collapsed.positions)
        p = {3, 3, 3};
    meshes.push_back({"collapsed_tetrahedron", collapsed});
    return meshes;
}

std::vector<pmc::codec::EncodeOptions> option_sets() {
    std::vector<pmc::codec::EncodeOptions> sets(4);
    sets[1].bits = 4;
    sets[1].lifting = false;
    sets[2].bits = 20;
    sets[2].adaptive_quantization = true;
    sets[3].connectivity_prediction = false;
    sets[3].curvature_prediction = false;
    return sets;
}

bool write_streams(const fs::path& out, const synthetic::NamedMesh& m) {
    bool ok = true;
    const auto sets = option_sets();
    for (std::size_t k = 0; k < sets.size(); ++k) {
        const auto encoded = pmc::codec::encode(m.mesh, sets[k]);
        if (!encoded.ok())
            continue;
        const std::string name = m.name + "-" + std::to_string(k) + ".pmc";
        ok &= write(out / "decode" / name, as_text(encoded->bytes));
        // inspect() reads the header and the records the prefix holds: LOD 0's, and a few
        // bytes of the next.
        {
            const std::size_t end =
                std::min<std::size_t>(static_cast<std::size_t>(encoded->info.lods[0].byte_end) + 16,
                                      encoded->bytes.size());
            const std::vector<std::uint8_t> head(encoded->bytes.begin(),
                                                 encoded->bytes.begin() + end);
            ok &= write(out / "inspect" / name, as_text(head));
        }
    }
    return ok;
}

bool write_mesh_files(const fs::path& out, const synthetic::NamedMesh& m) {
    using pmc::io::MeshFormat;
    using pmc::io::PlyEncoding;
    const fs::path dir = out / "mesh_readers";
    bool ok = write(dir / (m.name + ".off"), pmc::io::format_mesh(m.mesh, MeshFormat::off));
    ok &= write(dir / (m.name + ".obj"), pmc::io::format_mesh(m.mesh, MeshFormat::obj));
    for (const auto& [encoding, suffix] : {std::pair{PlyEncoding::ascii, "-ascii.ply"},
                                           std::pair{PlyEncoding::binary_little_endian, "-le.ply"},
                                           std::pair{PlyEncoding::binary_big_endian, "-be.ply"}}) {
        ok &= write(dir / (m.name + suffix),
                    pmc::io::format_mesh(m.mesh, MeshFormat::ply, {encoding}));
    }
    return ok;
}

bool write_roundtrip_inputs(const fs::path& out, const std::vector<synthetic::NamedMesh>& meshes) {
    const fs::path dir = out / "roundtrip";
    bool ok = true;
    // Options: default bits and every flag but adaptive; low bits without lifting; adaptive.
    const std::string options[] = {std::string{8, 7}, std::string{0, 1}, std::string{16, 15}};
    std::size_t k = 0;
    for (const synthetic::NamedMesh& m : meshes) {
        if (m.mesh.vertex_count() > 300)
            continue;
        const std::string& o = options[k++ % std::size(options)];
        ok &= write(dir / (m.name + ".off.in"),
                    o + pmc::io::format_mesh(m.mesh, pmc::io::MeshFormat::off));
    }
    for (char family = 0; family < 12; ++family) {
        const std::string input{8, static_cast<char>(0x87), family, 5, 3, 0, 0, 0, 127, 127, 127};
        ok &= write(dir / ("family-" + std::to_string(int{family}) + ".in"), input);
    }
    return ok;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: pmc_fuzz_seeds DIR\n");
        return 2;
    }
    const fs::path out = argv[1];
    for (const char* target : {"decode", "inspect", "mesh_readers", "roundtrip"})
        fs::create_directories(out / target);
    const std::vector<synthetic::NamedMesh> meshes = seed_meshes();
    bool ok = write_roundtrip_inputs(out, meshes);
    for (const synthetic::NamedMesh& m : meshes) {
        ok &= write_streams(out, m);
        ok &= write_mesh_files(out, m);
    }
    return ok ? 0 : 1;
}

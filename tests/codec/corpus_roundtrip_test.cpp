// Every manifold mesh of the shared corpus ($PMC_CORPUS_DIR, MANIFEST.tsv's `manifold` column)
// round-trips exactly at 10 and 12 bits, and every intermediate LOD decodes to a valid
// 2-manifold whose counts match the LOD table. Skips, saying so, without the corpus.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mesh_compare.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/io/mesh_file.hpp"

namespace pmc::codec {
namespace {

std::vector<std::string> manifold_corpus_files(std::filesystem::path& dir) {
    const char* env = std::getenv("PMC_CORPUS_DIR");
    if (env == nullptr || !std::filesystem::exists(std::filesystem::path(env) / "MANIFEST.tsv"))
        return {};
    dir = env;
    std::ifstream manifest(dir / "MANIFEST.tsv");
    std::string line;
    std::getline(manifest, line);  // column names
    std::vector<std::string> files;
    while (std::getline(manifest, line)) {
        std::vector<std::string> cols;
        std::stringstream ss(line);
        std::string col;
        while (std::getline(ss, col, '\t'))
            cols.push_back(col);
        if (cols.size() > 7 && cols[7] == "yes")
            files.push_back(cols[0]);
    }
    return files;
}

TEST(CorpusRoundTrip, EveryManifoldMeshAtTenAndTwelveBits) {
    std::filesystem::path dir;
    const auto files = manifold_corpus_files(dir);
    if (files.empty())
        GTEST_SKIP() << "PMC_CORPUS_DIR is not set or has no MANIFEST.tsv";
    for (const std::string& file : files) {
        SCOPED_TRACE(file);
        auto mesh = io::read_mesh_file(dir / file);
        ASSERT_TRUE(mesh.ok()) << mesh.error().message;
        for (int bits : {10, 12}) {
            SCOPED_TRACE("bits " + std::to_string(bits));
            EncodeOptions options;
            options.bits = bits;
            auto encoded = encode(*mesh, options);
            ASSERT_TRUE(encoded.ok()) << encoded.error().message;
            auto full = decode(encoded->bytes);
            ASSERT_TRUE(full.ok()) << full.error().message;
            ASSERT_TRUE(full->complete);
            EXPECT_TRUE(test::same_mesh_exactly(*mesh, full->mesh, encoded->vertex_order,
                                                encoded->info.step));
            if (bits != 12)
                continue;
            // Intermediate LODs: all of them on small meshes, a spread on large ones.
            const auto& lods = encoded->info.lods;
            const std::size_t stride = mesh->face_count() > 30000 ? lods.size() / 4 + 1 : 1;
            for (std::size_t k = 0; k + 1 < lods.size(); k += stride) {
                auto lod = decode(std::span(encoded->bytes).first(lods[k].byte_end));
                ASSERT_TRUE(lod.ok()) << "LOD " << k << ": " << lod.error().message;
                EXPECT_EQ(lod->mesh.vertex_count(), lods[k].vertices) << "LOD " << k;
                EXPECT_EQ(lod->mesh.face_count(), lods[k].faces) << "LOD " << k;
                EXPECT_TRUE(test::is_valid_manifold(lod->mesh)) << "LOD " << k;
            }
        }
    }
}

}  // namespace
}  // namespace pmc::codec

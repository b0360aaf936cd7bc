// Every manifold mesh of the shared corpus ($PMC_CORPUS_DIR, MANIFEST.tsv's `manifold` column)
// round-trips exactly at 10 and 12 bits, and every intermediate LOD decodes to a valid
// 2-manifold whose counts match the LOD table; every other mesh file of it and of the
// attribute corpus ($PMC_CORPUS_ATTRIBUTES_DIR) is cut and restored exactly, but for the one
// with broken indices, refused by name. Skips, saying so, without the corpora.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "attribute_compare.hpp"
#include "mesh_compare.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/mesh_file.hpp"

namespace pmc::codec {
namespace {

// The rows of `variable`'s folder's MANIFEST.tsv (column names dropped), or none without it.
std::vector<std::vector<std::string>> manifest_rows(const char* variable,
                                                    std::filesystem::path& dir) {
    const char* env = std::getenv(variable);
    if (env == nullptr || !std::filesystem::exists(std::filesystem::path(env) / "MANIFEST.tsv"))
        return {};
    dir = env;
    std::ifstream manifest(dir / "MANIFEST.tsv");
    std::string line;
    std::getline(manifest, line);  // column names
    std::vector<std::vector<std::string>> rows;
    while (std::getline(manifest, line)) {
        std::vector<std::string> cols;
        std::stringstream ss(line);
        std::string col;
        while (std::getline(ss, col, '\t'))
            cols.push_back(col);
        rows.push_back(std::move(cols));
    }
    return rows;
}

std::vector<std::string> manifold_corpus_files(std::filesystem::path& dir) {
    std::vector<std::string> files;
    for (const auto& cols : manifest_rows("PMC_CORPUS_DIR", dir)) {
        if (cols.size() > 7 && cols[7] == "yes")
            files.push_back(cols[0]);
    }
    return files;
}

// The one corpus file that is rightly refused: four of its faces use OBJ index 0.
constexpr const char* k_broken_corpus_file = "triceratops-badindex.obj";

enum class Lods { checked, skipped };

// The full stream restores `mesh` exactly, and every LOD before the last (a spread of them on
// large meshes) is a valid 2-manifold with its table's counts.
void expect_round_trip(const Mesh& mesh, const EncodeOptions& options, Lods lods_check) {
    auto encoded = encode(mesh, options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    auto full = decode(encoded->bytes);
    ASSERT_TRUE(full.ok()) << full.error().message;
    ASSERT_TRUE(full->complete);
    EXPECT_TRUE(
        test::same_mesh_exactly(mesh, full->mesh, encoded->vertex_order, encoded->info.step));
    EXPECT_TRUE(
        test::same_attributes(mesh, full->mesh, encoded->vertex_order, encoded->info.attributes));
    if (lods_check == Lods::skipped)
        return;
    const auto& lods = encoded->info.lods;
    const std::size_t stride = mesh.face_count() > 30000 ? lods.size() / 4 + 1 : 1;
    for (std::size_t k = 0; k + 1 < lods.size(); k += stride) {
        auto lod = decode(std::span(encoded->bytes).first(lods[k].byte_end));
        ASSERT_TRUE(lod.ok()) << "LOD " << k << ": " << lod.error().message;
        EXPECT_EQ(lod->mesh.vertex_count(), lods[k].vertices) << "LOD " << k;
        EXPECT_EQ(lod->mesh.face_count(), lods[k].faces) << "LOD " << k;
        EXPECT_TRUE(test::is_valid_manifold(lod->mesh)) << "LOD " << k;
        EXPECT_TRUE(check_mesh_elements(lod->mesh).ok()) << "LOD " << k << "'s attributes";
    }
}

enum class Exactness { quantized, also_exact };

// The file with everything it holds: nothing of it may be left unkept (mesh_file.hpp).
void expect_restored(const std::filesystem::path& file,
                     Exactness exactness = Exactness::quantized) {
    SCOPED_TRACE(file.string());
    auto contents = io::read_mesh_contents(file);
    ASSERT_TRUE(contents.ok()) << contents.error().message;
    expect_round_trip(contents->mesh, {}, Lods::checked);
    if (exactness == Exactness::also_exact) {
        EXPECT_TRUE(contents->not_kept.empty()) << io::not_kept_text(contents->not_kept);
        EncodeOptions exact;
        exact.exact_positions = exact.exact_attributes = true;
        expect_round_trip(contents->mesh, exact, Lods::skipped);
    }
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
            expect_round_trip(*mesh, options, bits == 12 ? Lods::checked : Lods::skipped);
        }
    }
}

// The corpus meshes that are not 2-manifolds (MANIFEST.tsv's `manifold` = no): each is cut,
// coded and restored exactly at 12 bits; only the one with broken indices is refused.
TEST(CorpusRoundTrip, EveryOtherCorpusMeshIsRestored) {
    std::filesystem::path dir;
    const auto rows = manifest_rows("PMC_CORPUS_DIR", dir);
    if (rows.empty())
        GTEST_SKIP() << "PMC_CORPUS_DIR is not set or has no MANIFEST.tsv";
    bool refused_broken = false;
    for (const auto& cols : rows) {
        if (cols.size() <= 7 || cols[7] != "no")
            continue;
        if (cols[0] == k_broken_corpus_file) {
            auto mesh = io::read_mesh_file(dir / cols[0]);
            ASSERT_FALSE(mesh.ok());
            EXPECT_EQ(mesh.error().code, ErrorCode::invalid_mesh) << mesh.error().message;
            EXPECT_NE(mesh.error().message.find(cols[0]), std::string::npos);
            refused_broken = true;
            continue;
        }
        expect_restored(dir / cols[0]);
    }
    EXPECT_TRUE(refused_broken) << k_broken_corpus_file << " is not in the manifest";
}

// Every mesh file of the attribute corpus (PMC_CORPUS_ATTRIBUTES_DIR; material libraries
// aside), manifold or not, restored with all its attributes: quantized, and bit for bit with
// exact positions and attributes.
TEST(CorpusRoundTrip, EveryAttributeCorpusMeshIsRestored) {
    std::filesystem::path dir;
    const auto rows = manifest_rows("PMC_CORPUS_ATTRIBUTES_DIR", dir);
    if (rows.empty())
        GTEST_SKIP() << "PMC_CORPUS_ATTRIBUTES_DIR is not set or has no MANIFEST.tsv";
    std::size_t meshes = 0;
    for (const auto& cols : rows) {
        if (cols.size() < 3 || cols[2] == "-")  // a material library
            continue;
        expect_restored(dir / cols[0], Exactness::also_exact);
        ++meshes;
    }
    EXPECT_GT(meshes, 0u);
}

}  // namespace
}  // namespace pmc::codec

// The whole archive path with the real codec: a mesh file is prepared (read, encoded, Draco
// baseline), committed, and read back LOD by LOD the way pmc-get reads it. For every LOD K the
// prefix read is exactly lods[K].byte_end bytes and decodes to the same mesh as
// codec::decode of that prefix of the stream (and as `pmc decode --lod K` of the whole stream).
// The pmc-get binary itself, when built, is checked on the budget edge cases.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <iomanip>
#include <sstream>

#include <array>
#include <cctype>
#include <cstdio>

#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "pmc/storage/archiver.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/fetch.hpp"
#include "pmc/storage/paths.hpp"
#include "pmc/storage/stream_store.hpp"
#include "temp_dir.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

void expect_same_mesh(const Mesh& a, const Mesh& b, const std::string& what) {
    EXPECT_EQ(a.positions, b.positions) << what;
    EXPECT_EQ(a.face_offsets, b.face_offsets) << what;
    EXPECT_EQ(a.face_indices, b.face_indices) << what;
}

class ArchiveEndToEnd : public test::CatalogBackendTest {
  protected:
    void SetUp() override {
        CatalogBackendTest::SetUp();
        if (IsSkipped())
            return;
        auto archive =
            open_archive({catalog_location(), temp_path() / "streams"}, ArchiveAccess::write);
        ASSERT_TRUE(archive.ok()) << archive.error().message;
        m_archive.emplace(std::move(archive).value());
    }

    std::filesystem::path write_mesh(const std::string& file, const Mesh& mesh) {
        const auto path = temp_path() / "src" / file;
        std::filesystem::create_directories(path.parent_path());
        const Status written = io::write_mesh_file(mesh, path);
        EXPECT_TRUE(written.ok()) << (written.ok() ? "" : written.error().message);
        return path;
    }

    ArchiveOutcome archive(const std::filesystem::path& source, bool draco = true) {
        ArchiveRequest request;
        request.source = source;
        request.name = archive_name(source, temp_path() / "src").value();
        request.draco_baseline = draco;
        const PreparedArchive prepared = prepare_archive(request);
        Archiver archiver(catalog(), store());
        auto outcome = archiver.commit(prepared);
        EXPECT_TRUE(outcome.ok()) << outcome.error().message;
        return outcome.ok() ? *outcome : ArchiveOutcome{};
    }

    Catalog& catalog() { return m_archive->catalog; }
    // The catalog as pmc-get's --db, quoted for the shell.
    std::string db_flag() const {
        return test::shell_quoted(is_postgres() ? catalog_location().uri()
                                                : catalog_location().sqlite_path().string());
    }
    StreamStore& store() { return m_archive->store; }

    std::optional<Archive> m_archive;
};

TEST_P(ArchiveEndToEnd, EveryLodReadsExactlyItsPrefixAndDecodesLikeTheCodec) {
    const auto source = write_mesh("shapes/torus.off", io::synthetic::quad_torus(24, 16));
    const ArchiveOutcome outcome = archive(source);
    ASSERT_EQ(outcome.status, EntryStatus::archived) << outcome.error->message;
    EXPECT_EQ(outcome.name, "shapes/torus");
    ASSERT_TRUE(outcome.draco_bytes.has_value());

    const CatalogEntry entry = catalog().find("torus").value();
    ASSERT_GE(entry.lods.size(), 2u) << "want several LODs to check";
    EXPECT_EQ(entry.degree_histogram, "4:384");
    EXPECT_EQ(entry.vertices, 384u);
    const std::vector<std::uint8_t> stream =
        store().read_prefix(entry.stream->location, entry.stream->bytes).value();

    for (std::uint32_t k = 0; k < entry.lods.size(); ++k) {
        const std::string what = "LOD " + std::to_string(k);
        auto fetched =
            fetch_prefix(catalog(), store(), "shapes/torus",
                         [k](const CatalogEntry&) -> Result<std::uint32_t> { return k; });
        ASSERT_TRUE(fetched.ok()) << fetched.error().message;
        EXPECT_EQ(fetched->bytes_read, entry.lods[k].byte_end) << what;
        ASSERT_EQ(fetched->prefix.size(), entry.lods[k].byte_end) << what;
        auto decoded = decode_prefix(*fetched);
        ASSERT_TRUE(decoded.ok()) << decoded.error().message;
        EXPECT_EQ(decoded->lod, k);

        // The oracle: the codec on its own, on the same prefix (its own allocation, so the
        // sanitizer sees its bounds) and on the whole stream limited to K.
        const std::vector<std::uint8_t> prefix(
            stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(entry.lods[k].byte_end));
        auto reference = codec::decode(prefix);
        ASSERT_TRUE(reference.ok()) << reference.error().message;
        expect_same_mesh(decoded->mesh, reference->mesh, what);
        codec::DecodeLimits limits;
        limits.max_lod = k;
        auto limited = codec::decode(stream, limits);
        ASSERT_TRUE(limited.ok());
        expect_same_mesh(decoded->mesh, limited->mesh, what + " (decode --lod)");
    }
}

TEST_P(ArchiveEndToEnd, ReArchivingAChangedSourceReplacesItsStream) {
    const auto source = write_mesh("sphere.off", io::synthetic::triangle_sphere(2));
    ASSERT_EQ(archive(source, false).status, EntryStatus::archived);
    const CatalogEntry first = catalog().get("sphere")->value();
    EXPECT_FALSE(first.draco_bytes.has_value());
    Archiver archiver(catalog(), store());
    EXPECT_TRUE(*archiver.is_unchanged(source, "sphere"));

    write_mesh("sphere.off", io::synthetic::bumpy_sphere(2, 7));
    EXPECT_FALSE(*archiver.is_unchanged(source, "sphere"));
    ASSERT_EQ(archive(source).status, EntryStatus::archived);
    const CatalogEntry second = catalog().get("sphere")->value();
    EXPECT_EQ(second.id, first.id);
    EXPECT_NE(second.stream->location, first.stream->location);
    EXPECT_FALSE(store().contains(first.stream->location));
    EXPECT_TRUE(second.draco_bytes.has_value());
}

TEST_P(ArchiveEndToEnd, BadSourceIsRecordedAndAGoodOldStreamKept) {
    const auto source = write_mesh("cube.off", io::synthetic::quad_grid(4, 4));
    ASSERT_EQ(archive(source).status, EntryStatus::archived);
    const std::string good = catalog().get("cube")->value().stream->location;
    // A face names a vertex the file does not have.
    const auto bad = temp_dir().write_file(
        "src/cube.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 1 4\n");
    const ArchiveOutcome failed = archive(bad);
    EXPECT_EQ(failed.status, EntryStatus::failed);
    ASSERT_TRUE(failed.error.has_value());
    EXPECT_EQ(failed.error->code, ErrorCode::invalid_mesh) << failed.error->message;
    EXPECT_NE(failed.error->message.find("cube.off"), std::string::npos) << failed.error->message;
    EXPECT_TRUE(failed.kept_previous_stream);
    const CatalogEntry entry = catalog().get("cube")->value();
    EXPECT_EQ(entry.status, EntryStatus::failed);
    EXPECT_EQ(entry.stream->location, good);
    // Still served.
    auto fetched = fetch_prefix(catalog(), store(), "cube", [](const CatalogEntry& e) {
        return Result<std::uint32_t>(static_cast<std::uint32_t>(e.lods.size() - 1));
    });
    ASSERT_TRUE(fetched.ok()) << fetched.error().message;
    EXPECT_TRUE(decode_prefix(*fetched).ok());
}

TEST_P(ArchiveEndToEnd, UnreadableSourceFailsWithItsName) {
    ArchiveRequest request;
    request.source = temp_path() / "missing.ply";
    request.name = "missing";
    const PreparedArchive prepared = prepare_archive(request);
    ASSERT_TRUE(prepared.failed());
    EXPECT_EQ(prepared.error->code, ErrorCode::not_found);
    EXPECT_NE(prepared.error->message.find("missing.ply"), std::string::npos);
}

// ---- The pmc-get binary on the budget edge cases ---------------------------------------------

struct RunResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};

RunResult run(const std::string& command) {
    RunResult result;
    FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    if (pipe == nullptr) {
        return result;
    }
    std::array<char, 4096> buffer{};
    while (const std::size_t got = std::fread(buffer.data(), 1, buffer.size(), pipe)) {
        result.output.append(buffer.data(), got);
    }
    const int status = ::pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

std::optional<std::uint64_t> bytes_read_in(const std::string& output) {
    const std::size_t at = output.find(" bytes read");
    if (at == std::string::npos) {
        return std::nullopt;
    }
    std::size_t start = at;
    while (start > 0 && std::isdigit(static_cast<unsigned char>(output[start - 1]))) {
        --start;
    }
    if (start == at) {
        return std::nullopt;
    }
    return std::stoull(output.substr(start, at - start));
}

TEST_P(ArchiveEndToEnd, PmcGetBudgetEdgeCases) {
    const std::filesystem::path pmc_get = std::filesystem::path(PMC_BINARY_DIR) / "cli" / "pmc-get";
    if (!std::filesystem::exists(pmc_get)) {
        GTEST_SKIP() << pmc_get << " is not built";
    }
    const auto source = write_mesh("grid.off", io::synthetic::grid_with_holes(12, 2));
    ASSERT_EQ(archive(source).status, EntryStatus::archived);
    const CatalogEntry entry = catalog().get("grid")->value();
    ASSERT_GE(entry.lods.size(), 2u);
    const std::string options = " --db " + db_flag() + " -o " + (temp_path() / "out.off").string();
    const std::string base = pmc_get.string() + " grid" + options;
    for (std::uint32_t k = 0; k < entry.lods.size(); ++k) {
        const std::uint64_t end = entry.lods[k].byte_end;
        // Exactly at the byte end: that LOD.
        RunResult at = run(base + " --max-bytes " + std::to_string(end));
        ASSERT_EQ(at.exit_code, 0) << at.output;
        EXPECT_EQ(bytes_read_in(at.output), end) << at.output;
        EXPECT_NE(at.output.find("LOD " + std::to_string(k)), std::string::npos) << at.output;
        auto written = io::read_mesh_file(temp_path() / "out.off");
        ASSERT_TRUE(written.ok()) << written.error().message;
        EXPECT_EQ(written->vertex_count(), entry.lods[k].vertices);
        EXPECT_EQ(written->face_count(), entry.lods[k].faces);
        // One byte below: the LOD before (k > 0).
        if (k > 0) {
            RunResult below = run(base + " --max-bytes " + std::to_string(end - 1));
            ASSERT_EQ(below.exit_code, 0) << below.output;
            EXPECT_EQ(bytes_read_in(below.output), entry.lods[k - 1].byte_end) << below.output;
        }
    }
    // Below the base mesh: fails, naming the smallest budget that works.
    RunResult too_small = run(base + " --max-bytes " + std::to_string(entry.lods[0].byte_end - 1));
    EXPECT_NE(too_small.exit_code, 0);
    EXPECT_NE(too_small.output.find(std::to_string(entry.lods[0].byte_end)), std::string::npos)
        << too_small.output;
    // --lod and stdout.
    RunResult to_stdout = run(pmc_get.string() + " grid --lod 0 -o - --db " + db_flag());
    ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.output;
    EXPECT_NE(to_stdout.output.find("OFF"), std::string::npos);
    // Unknown name: close matches.
    RunResult unknown = run(pmc_get.string() + " gird --max-bytes 1M" + options);
    EXPECT_NE(unknown.exit_code, 0);
    EXPECT_NE(unknown.output.find("did you mean: grid"), std::string::npos) << unknown.output;
}

// --max-error reads only the prefix of the LOD it picks (the catalog holds every LOD's stored
// error), with --hausdorff the maximum; --triangulate writes triangles.
TEST_P(ArchiveEndToEnd, PmcGetMaxErrorReadsOnlyThePrefixOfTheLodItPicks) {
    const std::filesystem::path pmc_get = std::filesystem::path(PMC_BINARY_DIR) / "cli" / "pmc-get";
    if (!std::filesystem::exists(pmc_get)) {
        GTEST_SKIP() << pmc_get << " is not built";
    }
    const auto source = write_mesh("sphere.off", io::synthetic::bumpy_sphere(3, 8));
    ASSERT_EQ(archive(source).status, EntryStatus::archived);
    const CatalogEntry entry = catalog().get("sphere")->value();
    ASSERT_GE(entry.lods.size(), 3u);
    const std::string base = pmc_get.string() + " sphere --db " + db_flag() + " -o " +
                             (temp_path() / "out.off").string();
    for (const bool hausdorff : {false, true}) {
        for (std::uint32_t k = 0; k < entry.lods.size(); ++k) {
            ASSERT_TRUE(entry.lods[k].distortion);
            auto error_of = [&](std::uint32_t i) {
                return hausdorff ? entry.lods[i].distortion->hausdorff
                                 : entry.lods[i].distortion->rms;
            };
            std::uint32_t expected = 0;
            while (error_of(expected) > error_of(k))
                ++expected;
            std::ostringstream bound;
            bound << std::setprecision(17) << error_of(k);
            RunResult got =
                run(base + " --max-error " + bound.str() + (hausdorff ? " --hausdorff" : ""));
            ASSERT_EQ(got.exit_code, 0) << got.output;
            EXPECT_NE(got.output.find("LOD " + std::to_string(expected) + " "), std::string::npos)
                << got.output;
            EXPECT_EQ(bytes_read_in(got.output), entry.lods[expected].byte_end) << got.output;
        }
    }
    RunResult triangles = run(base + " --lod 1 --triangulate");
    ASSERT_EQ(triangles.exit_code, 0) << triangles.output;
    auto written = io::read_mesh_file(temp_path() / "out.off");
    ASSERT_TRUE(written.ok()) << written.error().message;
    for (std::size_t f = 0; f < written->face_count(); ++f)
        EXPECT_EQ(written->face_degree(f), 3u);
    EXPECT_EQ(written->vertex_count(), entry.lods[1].vertices);
    RunResult impossible = run(base + " --max-error 1e-12");
    EXPECT_NE(impossible.exit_code, 0);
    EXPECT_NE(impossible.output.find("no LOD has"), std::string::npos) << impossible.output;
}

// The commands people run, through the binary, on either backend: pmc add (and its rerun),
// pmc list, pmc show, and pmc-get's suffix lookup with its ambiguity error.
TEST_P(ArchiveEndToEnd, PmcAddListShowAndSuffixLookupsBehaveAlikeOnBothBackends) {
    const std::filesystem::path bin = std::filesystem::path(PMC_BINARY_DIR) / "cli";
    if (!std::filesystem::exists(bin / "pmc") || !std::filesystem::exists(bin / "pmc-get")) {
        GTEST_SKIP() << "pmc and pmc-get are not built";
    }
    const auto lion = write_mesh("statues/lion.off", io::synthetic::quad_torus(10, 6));
    const auto cat = write_mesh("statues/cat.off", io::synthetic::triangle_sphere(2));
    const auto other_lion = write_mesh("garden/lion.off", io::synthetic::quad_torus(12, 6));
    const std::string db = " --db " + db_flag();
    const std::string add = (bin / "pmc").string() + " add --no-draco-baseline --root " +
                            (temp_path() / "src").string() + db + " " + lion.string() + " " +
                            cat.string() + " " + other_lion.string();
    const RunResult added = run(add);
    ASSERT_EQ(added.exit_code, 0) << added.output;
    const RunResult again = run(add);
    ASSERT_EQ(again.exit_code, 0) << again.output;
    EXPECT_NE(again.output.find("unchanged"), std::string::npos) << again.output;

    const RunResult listed = run((bin / "pmc").string() + " list" + db);
    ASSERT_EQ(listed.exit_code, 0) << listed.output;
    for (const char* name : {"statues/lion", "statues/cat", "garden/lion"})
        EXPECT_NE(listed.output.find(name), std::string::npos) << name << "\n" << listed.output;

    const CatalogEntry entry = catalog().get("statues/cat")->value();
    const RunResult shown = run((bin / "pmc").string() + " show cat" + db);
    ASSERT_EQ(shown.exit_code, 0) << shown.output;
    EXPECT_NE(shown.output.find("statues/cat"), std::string::npos) << shown.output;
    EXPECT_NE(shown.output.find(std::to_string(entry.lods.back().byte_end)), std::string::npos)
        << shown.output;

    const std::string out = " -o " + (temp_path() / "out.off").string();
    const RunResult by_suffix = run((bin / "pmc-get").string() + " cat --lod 0" + db + out);
    EXPECT_EQ(by_suffix.exit_code, 0) << by_suffix.output;
    const RunResult by_path = run((bin / "pmc-get").string() + " statues/lion --lod 0" + db + out);
    EXPECT_EQ(by_path.exit_code, 0) << by_path.output;
    const RunResult ambiguous = run((bin / "pmc-get").string() + " lion --lod 0" + db + out);
    EXPECT_NE(ambiguous.exit_code, 0);
    EXPECT_NE(ambiguous.output.find("ambiguous: garden/lion, statues/lion"), std::string::npos)
        << ambiguous.output;
}

INSTANTIATE_TEST_SUITE_P(Backends, ArchiveEndToEnd, PMC_CATALOG_BACKENDS);

}  // namespace
}  // namespace pmc::storage

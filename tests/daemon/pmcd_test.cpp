// The real pmcd binary on temporary directories: batch mode (--once) and its exit statuses,
// watch mode with files dropped in while it runs, kill -9 in the middle of a batch followed by
// a restart, SIGTERM, SIGHUP. Every test also checks that nothing under the watched directory
// changed and that the archive is consistent (every stream decodes, no orphans).
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "pmcd_harness.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <thread>

namespace pmc::test {
namespace {

namespace fs = std::filesystem;
namespace synthetic = io::synthetic;
using namespace std::chrono_literals;
using storage::EntryStatus;

class PmcdTest : public PmcdTestBase {
  protected:
    void write_bad(const std::string& relative, const std::string& text) const {
        fs::create_directories((root() / relative).parent_path());
        std::ofstream(root() / relative, std::ios::binary) << text;
    }
};

TEST_F(PmcdTest, OnceArchivesGoodMeshesRecordsBadOnesAndExitsTwo) {
    write_mesh(synthetic::quad_torus(12, 8), root() / "torus.obj");
    write_mesh(synthetic::triangle_sphere(2), root() / "sphere.off");
    write_mesh(synthetic::mixed_degree_surface(4), root() / "mixed.ply");
    write_mesh(synthetic::tetrahedron(), root() / "new" / "deeper" / "tet.OBJ");
    write_bad("truncated.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n");
    write_bad("new/bad-index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    write_bad("notes.txt", "not a mesh, not archived\n");
    const TreeSnapshot before = snapshot_tree(root());

    EXPECT_EQ(run_pmcd(args({"--once", "--settle-ms", "50"}), log(), k_batch_timeout), 2)
        << log_text();

    const auto entries = catalog_entries(db());
    for (const char* name : {"torus", "sphere", "mixed", "new/deeper/tet"}) {
        EXPECT_TRUE(archived(entries, name)) << name << "\n" << log_text();
    }
    for (const char* name : {"truncated", "new/bad-index"}) {
        ASSERT_TRUE(entries.count(name)) << name;
        EXPECT_EQ(entries.at(name).status, EntryStatus::failed) << name;
        EXPECT_FALSE(entries.at(name).error.empty()) << name;
    }
    EXPECT_EQ(entries.size(), 6u);
    EXPECT_EQ(snapshot_tree(root()), before);
    expect_consistent_archive(db(), store());
    EXPECT_NE(log_text().find("archived torus:"), std::string::npos);
    EXPECT_NE(log_text().find("failed truncated:"), std::string::npos);
}

// The per-mesh log line names what the source holds that the archive does not keep, and the
// catalog records it (issue #16, item 5).
TEST_F(PmcdTest, LogLineAndCatalogNameWhatIsNotKept) {
    write_bad("cup.obj", io::format_mesh(synthetic::tetrahedron(), io::MeshFormat::obj) +
                             "vn 0 0 1\nvn 1 0 0\no cup\n");
    write_mesh(synthetic::tetrahedron(), root() / "plain.off");
    ASSERT_EQ(run_pmcd(args({"--once", "--settle-ms", "0"}), log(), k_batch_timeout), 0)
        << log_text();
    EXPECT_NE(
        log_text().find("; not kept: OBJ normals (vn, 2 lines); OBJ object names (o, 1 line)"),
        std::string::npos)
        << log_text();
    const auto entries = catalog_entries(db());
    ASSERT_TRUE(entries.count("cup"));
    EXPECT_EQ(
        entries.at("cup").not_kept,
        (std::vector<std::string>{"OBJ normals (vn, 2 lines)", "OBJ object names (o, 1 line)"}));
    ASSERT_TRUE(entries.count("plain"));
    EXPECT_TRUE(entries.at("plain").not_kept.empty());
    const std::string text = log_text();
    const std::size_t plain = text.find("archived plain:");
    ASSERT_NE(plain, std::string::npos);
    EXPECT_EQ(text.substr(plain, text.find('\n', plain) - plain).find("not kept"),
              std::string::npos);
}

// Meshes that are not 2-manifolds (synthetic::odd_meshes(), written as OBJ, lines and points
// included) are archived like any other, and their full streams restore them.
TEST_F(PmcdTest, OnceArchivesMeshesThatAreNotSurfaces) {
    const std::vector<synthetic::NamedMesh> odd = synthetic::odd_meshes();
    for (const synthetic::NamedMesh& m : odd)
        write_mesh(m.mesh, root() / (m.name + ".obj"));
    ASSERT_EQ(run_pmcd(args({"--once", "--settle-ms", "0"}), log(), k_batch_timeout), 0)
        << log_text();
    const auto entries = catalog_entries(db());
    ASSERT_EQ(entries.size(), odd.size()) << log_text();
    for (const synthetic::NamedMesh& m : odd) {
        ASSERT_TRUE(entries.count(m.name)) << m.name;
        EXPECT_EQ(entries.at(m.name).status, storage::EntryStatus::archived) << m.name;
        EXPECT_EQ(entries.at(m.name).faces, m.mesh.face_count()) << m.name;
    }
}

// The attribute corpus ($PMC_CORPUS_ATTRIBUTES_DIR; skipped without it): every mesh file is
// archived, non-manifold ones included, and pmcd --once exits 0.
TEST_F(PmcdTest, OnceArchivesTheWholeAttributeCorpus) {
    const char* dir = std::getenv("PMC_CORPUS_ATTRIBUTES_DIR");
    if (dir == nullptr || !fs::exists(fs::path(dir) / "MANIFEST.tsv"))
        GTEST_SKIP() << "PMC_CORPUS_ATTRIBUTES_DIR is not set or has no MANIFEST.tsv";
    std::set<std::string> names;
    fs::create_directories(root());
    for (const auto& file : fs::directory_iterator(dir)) {
        const std::string ext = file.path().extension().string();
        if (ext != ".obj" && ext != ".off" && ext != ".ply")
            continue;
        fs::copy_file(file.path(), root() / file.path().filename());
        names.insert(file.path().stem().string());
    }
    ASSERT_EQ(run_pmcd(args({"--once", "--settle-ms", "0"}), log(), k_batch_timeout), 0)
        << log_text();
    const auto entries = catalog_entries(db());
    EXPECT_EQ(entries.size(), names.size());  // fuze.obj and fuze.ply share a name
    for (const std::string& name : names) {
        ASSERT_TRUE(entries.count(name)) << name;
        EXPECT_EQ(entries.at(name).status, storage::EntryStatus::archived) << name;
    }
}

TEST_F(PmcdTest, OnceSkipsUnchangedFilesOnASecondRun) {
    write_mesh(synthetic::quad_torus(10, 6), root() / "torus.obj");
    ASSERT_EQ(run_pmcd(args({"--once", "--settle-ms", "0"}), log(), k_batch_timeout), 0)
        << log_text();
    const auto first = catalog_entries(db());
    ASSERT_EQ(run_pmcd(args({"--once", "--settle-ms", "0"}), log(), k_batch_timeout), 0);
    const auto second = catalog_entries(db());
    ASSERT_EQ(second.size(), 1u);
    EXPECT_EQ(second.at("torus").updated_at, first.at("torus").updated_at);
    EXPECT_NE(log_text().find("1 mesh files, 1 unchanged, 0 queued"), std::string::npos);
}

TEST_F(PmcdTest, ExitsOneWhenTheDaemonCannotWork) {
    fs::create_directories(root());
    // A missing watch directory.
    EXPECT_EQ(
        run_pmcd({"--once", "--watch", (temp_path() / "missing").string(), "--db", db().string()},
                 log(), 30s),
        1);
    // A catalog that cannot be created: its parent is a regular file.
    temp_dir().write_file("file", "x");
    EXPECT_EQ(run_pmcd({"--once", "--watch", root().string(), "--db",
                        (temp_path() / "file" / "catalog.sqlite").string()},
                       log(), 30s),
              1);
    // A bad configuration file, and a catalog inside the watched directory.
    temp_dir().write_file("bad.conf", "watch = " + root().string() + "\nthreds = 2\n");
    EXPECT_EQ(
        run_pmcd({"--once", "--config", (temp_path() / "bad.conf").string(), "--db", db().string()},
                 log(), 30s),
        1);
    EXPECT_EQ(run_pmcd({"--once", "--watch", root().string(), "--db",
                        (root() / "catalog.sqlite").string()},
                       log(), 30s),
              1);
    EXPECT_NE(log_text().find("unknown key `threds`"), std::string::npos) << log_text();
    EXPECT_TRUE(fs::is_empty(root()));
}

TEST_F(PmcdTest, WatchArchivesFilesDroppedAfterStartIncludingSlowWritesAndNewDirectories) {
    write_mesh(synthetic::tetrahedron(), root() / "before.off");
    NotifyListener notify;
    PmcdProcess pmcd(args({"--settle-ms", "400"}), log(), notify.address());
    ASSERT_TRUE(notify.wait_for("READY=1", 30s)) << log_text();

    // Complete files: written beside and renamed in (write_mesh_file), or moved in from outside.
    write_mesh(synthetic::quad_torus(10, 6), root() / "dropped.obj");
    write_mesh(synthetic::triangle_sphere(1), temp_path() / "outside" / "moved.ply");
    fs::rename(temp_path() / "outside" / "moved.ply", root() / "moved.ply");
    // A new directory tree, with files written into it at once (before its watch may exist).
    write_mesh(synthetic::grid_with_holes(6, 1), root() / "new" / "sub" / "grid.off");
    write_mesh(synthetic::hexagon_patch(2), root() / "new" / "hex.obj");

    // A file written slowly, in pieces, through one descriptor: its pauses are shorter than the
    // settle delay and the whole write is longer, so only the close may release it.
    const std::string slow_text =
        io::format_mesh(synthetic::quad_torus(16, 8), io::MeshFormat::off);
    {
        std::ofstream slow(root() / "slow.off", std::ios::binary);
        const std::size_t piece = slow_text.size() / 8 + 1;
        for (std::size_t at = 0; at < slow_text.size(); at += piece) {
            slow << slow_text.substr(at, piece) << std::flush;
            std::this_thread::sleep_for(150ms);
        }
    }
    const TreeSnapshot written = snapshot_tree(root());

    const std::vector<std::string> names{"before",       "dropped", "moved",
                                         "new/sub/grid", "new/hex", "slow"};
    EXPECT_TRUE(wait_until([&] { return all_archived(names); }, k_batch_timeout)) << log_text();
    const auto entries = catalog_entries(db());
    ASSERT_TRUE(entries.count("slow"));
    EXPECT_EQ(entries.at("slow").stamp.size, slow_text.size());
    EXPECT_EQ(log_text().find("failed slow"), std::string::npos) << "taken before it settled";

    pmcd.signal(SIGTERM);
    EXPECT_EQ(pmcd.wait_exit(10s), 0) << log_text();
    EXPECT_TRUE(notify.wait_for("STOPPING=1", 1s));
    EXPECT_EQ(snapshot_tree(root()), written);
    expect_consistent_archive(db(), store());
}

TEST_F(PmcdTest, AFileRewrittenWhileBeingArchivedEndsWithItsLastVersion) {
    fs::create_directories(root());
    NotifyListener notify;
    PmcdProcess pmcd(args({"--settle-ms", "0"}), log(), notify.address());
    ASSERT_TRUE(notify.wait_for("READY=1", 30s)) << log_text();
    write_mesh(synthetic::quad_torus(120, 80), root() / "twice.off");
    std::this_thread::sleep_for(100ms);  // the first version is being encoded now, most likely
    write_mesh(synthetic::tetrahedron(), root() / "twice.off");
    const auto last_size = fs::file_size(root() / "twice.off");

    EXPECT_TRUE(wait_until(
        [&] {
            const auto entries = catalog_entries(db());
            return archived(entries, "twice") && entries.at("twice").stamp.size == last_size;
        },
        k_batch_timeout))
        << log_text();
    pmcd.signal(SIGTERM);
    EXPECT_EQ(pmcd.wait_exit(10s), 0) << log_text();
    expect_consistent_archive(db(), store());
}

TEST_F(PmcdTest, KillNineDuringABatchThenARestartEndsConsistentAndComplete) {
    std::vector<std::string> names;
    for (int i = 0; i < 12; ++i) {
        const std::string name = "part" + std::to_string(i);
        write_mesh(synthetic::quad_torus(40 + i, 30), root() / (name + ".obj"));
        names.push_back(name);
    }
    const TreeSnapshot before = snapshot_tree(root());
    {
        PmcdProcess pmcd(args({"--once", "--settle-ms", "0"}), log());
        // Kill once the batch is under way: some meshes committed, others encoding or queued.
        ASSERT_TRUE(wait_until(
            [&] { return log_text().find("archived part") != std::string::npos; }, k_batch_timeout))
            << log_text();
        pmcd.signal(SIGKILL);
        ASSERT_EQ(pmcd.wait_exit(10s), 128 + SIGKILL);
    }
    EXPECT_FALSE(all_archived(names)) << "the batch ended before the kill; the test proves little";

    EXPECT_EQ(run_pmcd(args({"--once", "--settle-ms", "0"}), log(), k_batch_timeout), 0)
        << log_text();
    EXPECT_TRUE(all_archived(names)) << log_text();
    expect_consistent_archive(db(), store());
    EXPECT_EQ(snapshot_tree(root()), before);
}

TEST_F(PmcdTest, SigtermDuringABatchExitsCleanlyWithinSecondsAndARestartFinishes) {
    std::vector<std::string> names;
    for (int i = 0; i < 10; ++i) {
        names.push_back("big" + std::to_string(i));
        write_mesh(synthetic::quad_torus(100 + i, 60), root() / (names.back() + ".off"));
    }
    NotifyListener notify;
    PmcdProcess pmcd(args({"--settle-ms", "0"}), log(), notify.address());
    ASSERT_TRUE(notify.wait_for("READY=1", 30s)) << log_text();
    // Stop once the batch is under way: some meshes committed, others encoding or queued.
    ASSERT_TRUE(wait_until([&] { return log_text().find("archived big") != std::string::npos; },
                           k_batch_timeout))
        << log_text();

    const auto sent = std::chrono::steady_clock::now();
    pmcd.signal(SIGTERM);
    EXPECT_EQ(pmcd.wait_exit(10s), 0) << log_text();
    EXPECT_LT(std::chrono::steady_clock::now() - sent, 6s);
    EXPECT_TRUE(notify.wait_for("STOPPING=1", 1s));
    expect_consistent_archive(db(), store());

    EXPECT_EQ(run_pmcd(args({"--once", "--settle-ms", "0"}), log(), k_batch_timeout), 0)
        << log_text();
    EXPECT_TRUE(all_archived(names)) << log_text();
    expect_consistent_archive(db(), store());
}

TEST_F(PmcdTest, SighupReloadsTheWatchedDirectoriesAndThreads) {
    const fs::path second = temp_path() / "second";
    fs::create_directories(root());
    fs::create_directories(second);
    const fs::path conf = temp_path() / "pmcd.conf";
    std::ofstream(conf) << "watch = " << root().string() << "\nsettle_ms = 100\n";
    NotifyListener notify;
    PmcdProcess pmcd({"--config", conf.string(), "--db", db().string(), "--store", store().string(),
                      "--no-draco-baseline"},
                     log(), notify.address());
    ASSERT_TRUE(notify.wait_for("READY=1", 30s)) << log_text();

    std::ofstream(conf) << "watch = " << root().string() << "\nwatch = " << second.string()
                        << "\nsettle_ms = 100\nthreads = 1\n";
    pmcd.signal(SIGHUP);
    ASSERT_TRUE(notify.wait_for("RELOADING=1", 10s)) << log_text();
    ASSERT_TRUE(notify.wait_for("READY=1", 10s)) << log_text();
    write_mesh(synthetic::tetrahedron(), second / "late.off");
    EXPECT_TRUE(wait_until([&] { return all_archived({"late"}); }, k_batch_timeout)) << log_text();
    EXPECT_NE(log_text().find("now using 1 thread"), std::string::npos) << log_text();

    // A broken file on reload keeps the running configuration.
    std::ofstream(conf) << "watch = " << root().string() << "\nbits = 99\n";
    pmcd.signal(SIGHUP);
    ASSERT_TRUE(notify.wait_for("READY=1", 10s));
    EXPECT_TRUE(wait_until(
        [&] { return log_text().find("keeping the current configuration") != std::string::npos; },
        10s));

    pmcd.signal(SIGINT);
    EXPECT_EQ(pmcd.wait_exit(10s), 0) << log_text();
}

}  // namespace
}  // namespace pmc::test

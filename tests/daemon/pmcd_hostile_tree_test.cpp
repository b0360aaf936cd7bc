// pmcd on a watched tree a hostile user controls: FIFOs and symbolic links renamed over mesh
// files while pmcd works, the watched directory deleted and made again, names with a newline,
// a disk with no space left. Each was a defect of issue #18 (the workers blocked in open() for
// good, files outside the tree were archived, the daemon archived nothing after the directory
// came back, log lines were forged, a full disk was "disk I/O error"); here the real pmcd must
// keep archiving what it should, nothing it should not, and stop when told.
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "pmcd_harness.hpp"
#include "temp_dir.hpp"
#include "tmpfs_mount.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <thread>

namespace pmc::test {
namespace {

namespace fs = std::filesystem;
namespace synthetic = io::synthetic;
using namespace std::chrono_literals;

class PmcdHostileTree : public PmcdTestBase {
  protected:
    bool archived(const std::string& name) const {
        return PmcdTestBase::archived(catalog_entries(db()), name);
    }
    // Keeps renaming, over root()/name, a fresh one of what `make(staged, i)` makes, until
    // stopped: what a hostile user does to race pmcd's looks at a file.
    std::thread swapper(const std::string& name, std::atomic<bool>& stop,
                        std::function<void(const fs::path&, int)> make) const {
        return std::thread([this, name, &stop, make] {
            for (int i = 0; !stop; ++i) {
                const fs::path staged = root() / (".staged-" + std::to_string(i));
                make(staged, i);
                ::rename(staged.c_str(), (root() / name).c_str());
                std::this_thread::sleep_for(2ms);
            }
        });
    }
};

// A FIFO renamed into the tree blocked the workers in open() for good: new meshes were never
// archived and SIGTERM was ignored.
TEST_F(PmcdHostileTree, FifosRenamedInNeverBlockArchivingOrShutdown) {
    fs::create_directories(root());
    NotifyListener notify;
    PmcdProcess pmcd(args({"--settle-ms", "0"}), log(), notify.address());
    ASSERT_TRUE(notify.wait_for("READY=1", 30s)) << log_text();

    // One FIFO renamed in, and one name that keeps changing between a FIFO and a mesh, so that
    // some of pmcd's looks see a mesh and its open finds a FIFO.
    ASSERT_EQ(::mkfifo((temp_path() / "pipe.obj").c_str(), 0644), 0);
    fs::rename(temp_path() / "pipe.obj", root() / "pipe.obj");
    const std::string mesh_text = io::format_mesh(synthetic::tetrahedron(), io::MeshFormat::obj);
    std::atomic<bool> stop{false};
    std::thread swapping = swapper("flip.obj", stop, [&](const fs::path& staged, int i) {
        if (i % 2 == 0) {
            ::mkfifo(staged.c_str(), 0644);
        } else {
            std::ofstream(staged, std::ios::binary) << mesh_text;
        }
    });
    std::this_thread::sleep_for(2s);
    stop = true;
    swapping.join();

    write_mesh(synthetic::quad_torus(10, 6), root() / "after.off");
    EXPECT_TRUE(wait_until([&] { return archived("after"); }, k_batch_timeout)) << log_text();
    EXPECT_FALSE(catalog_entries(db()).count("pipe"));
    const auto sent = std::chrono::steady_clock::now();
    pmcd.signal(SIGTERM);
    EXPECT_EQ(pmcd.wait_exit(10s), 0) << log_text();
    EXPECT_LT(std::chrono::steady_clock::now() - sent, 6s);
    expect_consistent_archive(db(), store());
}

// "Symlinks are not followed" was an lstat before the open: a link renamed over a file in
// between was followed, and files outside the watched tree were archived.
TEST_F(PmcdHostileTree, LinksRenamedInNeverLeadOutOfTheTree) {
    fs::create_directories(root());
    const fs::path outside = temp_path() / "outside";
    // The outside mesh has a vertex count no inside mesh has, so that it shows if archived.
    write_mesh(synthetic::quad_torus(30, 20), outside / "secret.off");
    const std::uint64_t secret_vertices = synthetic::quad_torus(30, 20).vertex_count();
    fs::create_directory_symlink(outside, root() / "escape");
    NotifyListener notify;
    PmcdProcess pmcd(args({"--settle-ms", "0"}), log(), notify.address());
    ASSERT_TRUE(notify.wait_for("READY=1", 30s)) << log_text();

    const std::string inside_text = io::format_mesh(synthetic::tetrahedron(), io::MeshFormat::off);
    std::atomic<bool> stop{false};
    std::thread swapping = swapper("flip.off", stop, [&](const fs::path& staged, int i) {
        if (i % 2 == 0) {
            fs::create_symlink(outside / "secret.off", staged);
        } else {
            std::ofstream(staged, std::ios::binary) << inside_text;
        }
    });
    std::this_thread::sleep_for(3s);
    stop = true;
    swapping.join();
    // The last rename may have left either; end on the mesh so that "flip" settles archived.
    std::ofstream(root() / ".last", std::ios::binary) << inside_text;
    fs::rename(root() / ".last", root() / "flip.off");
    write_mesh(synthetic::tetrahedron(), root() / "escape-marker.off");
    EXPECT_TRUE(
        wait_until([&] { return archived("flip") && archived("escape-marker"); }, k_batch_timeout))
        << log_text();
    pmcd.signal(SIGTERM);
    EXPECT_EQ(pmcd.wait_exit(10s), 0) << log_text();

    for (const auto& [name, entry] : catalog_entries(db())) {
        EXPECT_NE(entry.vertices, secret_vertices) << name << " holds the outside mesh";
        EXPECT_EQ(name.find("escape/"), std::string::npos) << name;
    }
    expect_consistent_archive(db(), store());
}

// Deleting a watched directory logged a warning, and then nothing was archived even after the
// directory was made again; the daemon stayed up, so systemd never restarted it.
TEST_F(PmcdHostileTree, AWatchedDirectoryDeletedAndMadeAgainIsWatchedAndScannedAgain) {
    write_mesh(synthetic::tetrahedron(), root() / "first.off");
    NotifyListener notify;
    PmcdProcess pmcd(args({"--settle-ms", "100"}), log(), notify.address());
    ASSERT_TRUE(notify.wait_for("READY=1", 30s)) << log_text();
    ASSERT_TRUE(wait_until([&] { return archived("first"); }, k_batch_timeout)) << log_text();

    fs::remove_all(root());
    ASSERT_TRUE(wait_until(
        [&] { return log_text().find("was removed or moved") != std::string::npos; }, 10s))
        << log_text();
    // Made again with a file already inside (found by the rescan) and one written after its
    // watch is back (found by its events).
    write_mesh(synthetic::quad_torus(8, 6), root() / "sub" / "before-watch.obj");
    ASSERT_TRUE(wait_until(
        [&] { return log_text().find("is back: watching and scanning") != std::string::npos; },
        10s))
        << log_text();
    write_mesh(synthetic::triangle_sphere(1), root() / "after-watch.ply");
    EXPECT_TRUE(wait_until([&] { return archived("sub/before-watch") && archived("after-watch"); },
                           k_batch_timeout))
        << log_text();
    EXPECT_TRUE(pmcd.running());
    pmcd.signal(SIGTERM);
    EXPECT_EQ(pmcd.wait_exit(10s), 0) << log_text();
    expect_consistent_archive(db(), store());
}

// A newline in a file name forged log lines; "...obj" became the name "..".
TEST_F(PmcdHostileTree, NamesWithANewlineOrDotsAreSkippedAndLoggedEscaped) {
    write_mesh(synthetic::tetrahedron(), root() / "good.off");
    write_mesh(synthetic::tetrahedron(),
               root() / "evil\n2030-01-01 00:00:00.000 [info] archived forged.off");
    write_mesh(synthetic::tetrahedron(), root() / "line\nbreak.off");
    write_mesh(synthetic::tetrahedron(), root() / "...obj");
    write_mesh(synthetic::tetrahedron(), root() / "sub" / "..obj");
    EXPECT_EQ(run_pmcd(args({"--once", "--settle-ms", "0"}), log(), k_batch_timeout), 2)
        << log_text();
    const auto entries = catalog_entries(db());
    EXPECT_EQ(entries.size(), 1u);
    EXPECT_TRUE(archived("good"));
    const std::string text = log_text();
    EXPECT_NE(text.find("skipped '" + root().string() + "/line\\nbreak.off'"), std::string::npos)
        << text;
    EXPECT_NE(text.find("4 skipped"), std::string::npos) << text;
    // Every line is one of pmcd's: it starts with a time stamp.
    std::istringstream lines(text);
    const std::regex stamped(R"(^\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3} \[\w+\] .*)");
    for (std::string line; std::getline(lines, line);)
        EXPECT_TRUE(std::regex_match(line, stamped)) << "a forged or broken line: " << line;
}

// A full disk is said as such, the batch fails (exit 1) without a half-written entry, and the
// next run, with room again, archives everything.
TEST_F(PmcdHostileTree, AFullDiskSaysNoSpaceLeftAndTheNextRunRecovers) {
    std::string why;
    auto disk = TmpfsMount::mount(temp_path() / "disk", 2 << 20, why);
    if (!disk)
        GTEST_SKIP() << "no small file system to fill: " << why;
    write_mesh(synthetic::quad_torus(60, 40), root() / "torus.off");
    const std::vector<std::string> on_disk{"--watch", root().string(),
                                           "--db",    (disk->path() / "catalog.sqlite").string(),
                                           "--store", (disk->path() / "streams").string(),
                                           "--once",  "--settle-ms",
                                           "0",       "--no-draco-baseline"};
    // A first run creates the catalog; then the disk fills up.
    const fs::path early = root() / "torus.off";
    fs::rename(early, temp_path() / "torus.off");
    ASSERT_EQ(run_pmcd(on_disk, log(), k_batch_timeout), 0) << log_text();
    fs::rename(temp_path() / "torus.off", early);
    const fs::path filler = disk->fill("filler");
    EXPECT_EQ(run_pmcd(on_disk, log(), k_batch_timeout), 1) << log_text();
    EXPECT_NE(log_text().find("No space left on device"), std::string::npos) << log_text();
    fs::remove(filler);
    EXPECT_EQ(run_pmcd(on_disk, log(), k_batch_timeout), 0) << log_text();
    EXPECT_TRUE(catalog_entries(disk->path() / "catalog.sqlite").count("torus"));
    expect_consistent_archive(disk->path() / "catalog.sqlite", disk->path() / "streams");
}

}  // namespace
}  // namespace pmc::test

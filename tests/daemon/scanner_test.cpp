// The scanner on a real temporary tree: which files it queues, what it skips, in steps.
#include "pmc/daemon/scanner.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

namespace pmc::daemon {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class ScannerTest : public test::TempDirTest {
  protected:
    ScannerTest()
        : scanner([this](const fs::path& path) { return unchanged.count(path) > 0; },
                  [this](const fs::path& path, Settled settled) { queued[path] = settled; }) {
        scanner.set_settle(60s);
    }

    fs::path touch(const std::string& relative) {
        const fs::path path = temp_path() / relative;
        fs::create_directories(path.parent_path());
        std::ofstream(path) << "x";
        return path;
    }

    std::set<fs::path> unchanged;
    std::map<fs::path, Settled> queued;
    Scanner scanner;
};

TEST(MeshPathTest, KnowsTheThreeFormatsInAnyCase) {
    EXPECT_TRUE(is_mesh_path("a/b.off"));
    EXPECT_TRUE(is_mesh_path("b.OBJ"));
    EXPECT_TRUE(is_mesh_path("b.Ply"));
    EXPECT_FALSE(is_mesh_path("b.stl"));
    EXPECT_FALSE(is_mesh_path("obj"));
    EXPECT_FALSE(is_mesh_path(".b.obj.tmp-1-2"));
}

TEST_F(ScannerTest, QueuesNewMeshFilesAndSkipsUnchangedOnesOthersAndLinks) {
    const fs::path a = touch("a.obj");
    const fs::path b = touch("sub/deeper/b.PLY");
    const fs::path same = touch("sub/same.off");
    touch("notes.txt");
    fs::create_symlink(a, temp_path() / "link.obj");
    fs::create_directory_symlink(temp_path() / "sub", temp_path() / "linked-dir");
    unchanged.insert(same);

    scanner.add(temp_path());
    while (scanner.step(1)) {
    }
    EXPECT_EQ(queued.size(), 2u);
    EXPECT_TRUE(queued.count(a));
    EXPECT_TRUE(queued.count(b));
    EXPECT_EQ(scanner.counts().mesh_files, 3u);
    EXPECT_EQ(scanner.counts().unchanged, 1u);
    EXPECT_EQ(scanner.counts().queued, 2u);
    EXPECT_TRUE(scanner.idle());
}

TEST_F(ScannerTest, FilesModifiedWithinTheSettleDelayAreNotYetSettled) {
    const fs::path fresh = touch("fresh.obj");
    const fs::path old = touch("old.obj");
    fs::last_write_time(old, fs::file_time_type::clock::now() - 1h);
    scanner.add(temp_path());
    while (scanner.step(100)) {
    }
    EXPECT_EQ(queued.at(fresh), Settled::no);
    EXPECT_EQ(queued.at(old), Settled::yes);
}

TEST_F(ScannerTest, CancellingATreeDropsItsScan) {
    touch("a/x.obj");
    touch("b/y.obj");
    scanner.add(temp_path() / "a");
    scanner.add(temp_path() / "b");
    scanner.cancel(temp_path() / "a");
    while (scanner.step(100)) {
    }
    EXPECT_EQ(queued.size(), 1u);
    EXPECT_TRUE(queued.count(temp_path() / "b" / "y.obj"));
}

TEST_F(ScannerTest, AMissingDirectoryIsNoError) {
    scanner.add(temp_path() / "gone");
    EXPECT_FALSE(scanner.step(10));
    EXPECT_EQ(scanner.counts().unreadable, 0u);
}

}  // namespace
}  // namespace pmc::daemon

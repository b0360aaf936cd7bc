// The inotify watcher on a real temporary tree: file events, directories created or moved in
// later (watched at once, recursively), directories moved away, unwatching.
#include "pmc/daemon/inotify_watcher.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <poll.h>

#include <algorithm>
#include <fstream>

namespace pmc::daemon {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class WatcherTest : public test::TempDirTest {
  protected:
    void SetUp() override {
        fs::create_directories(root() / "existing" / "below");
        fs::create_directories(temp_path() / "outside");
        auto created = InotifyWatcher::create();
        ASSERT_TRUE(created.ok()) << created.error().message;
        watcher = std::move(*created);
        const Status watched = watcher->watch_tree(root());
        ASSERT_TRUE(watched.ok()) << watched.error().message;
    }

    fs::path root() const { return temp_path() / "root"; }

    // Collects events until one matches, for at most 5 s.
    bool saw(WatchEventKind kind, const fs::path& path) {
        const auto deadline = std::chrono::steady_clock::now() + 5s;
        for (;;) {
            const auto match = [&](const WatchEvent& e) {
                return e.kind == kind && e.path == path;
            };
            if (std::any_of(events.begin(), events.end(), match)) {
                return true;
            }
            if (std::chrono::steady_clock::now() >= deadline) {
                return false;
            }
            pollfd fd{watcher->descriptor(), POLLIN, 0};
            ::poll(&fd, 1, 100);
            auto more = watcher->read_events();
            EXPECT_TRUE(more.ok());
            if (more.ok()) {
                events.insert(events.end(), more->begin(), more->end());
            }
        }
    }

    std::unique_ptr<InotifyWatcher> watcher;
    std::vector<WatchEvent> events;
};

TEST_F(WatcherTest, ReportsWritesClosesAndRemovalsBelowTheRoot) {
    EXPECT_EQ(watcher->watch_count(), 3u);  // root, existing, existing/below
    const fs::path file = root() / "existing" / "below" / "a.obj";
    {
        std::ofstream out(file);
        out << "v 0 0 0\n" << std::flush;
        EXPECT_TRUE(saw(WatchEventKind::written, file));
    }
    EXPECT_TRUE(saw(WatchEventKind::closed, file));
    fs::remove(file);
    EXPECT_TRUE(saw(WatchEventKind::removed, file));
}

TEST_F(WatcherTest, AFileMovedInIsReportedAsMovedIn) {
    std::ofstream(temp_path() / "outside" / "b.off") << "OFF\n";
    fs::rename(temp_path() / "outside" / "b.off", root() / "b.off");
    EXPECT_TRUE(saw(WatchEventKind::moved_in, root() / "b.off"));
}

TEST_F(WatcherTest, NewDirectoriesAreWatchedRecursivelyAtOnce) {
    fs::create_directories(root() / "new" / "deeper");
    EXPECT_TRUE(saw(WatchEventKind::directory_added, root() / "new"));
    const fs::path file = root() / "new" / "deeper" / "c.ply";
    std::ofstream(file) << "ply\n";
    EXPECT_TRUE(saw(WatchEventKind::closed, file));

    // A whole tree moved in from outside.
    fs::create_directories(temp_path() / "outside" / "tree" / "sub");
    fs::rename(temp_path() / "outside" / "tree", root() / "tree");
    EXPECT_TRUE(saw(WatchEventKind::directory_added, root() / "tree"));
    std::ofstream(root() / "tree" / "sub" / "d.obj") << "v 0 0 0\n";
    EXPECT_TRUE(saw(WatchEventKind::closed, root() / "tree" / "sub" / "d.obj"));
}

TEST_F(WatcherTest, ADirectoryMovedAwayIsRemovedAndNoLongerWatched) {
    const std::size_t before = watcher->watch_count();
    fs::rename(root() / "existing", temp_path() / "outside" / "existing");
    EXPECT_TRUE(saw(WatchEventKind::removed, root() / "existing"));
    EXPECT_EQ(watcher->watch_count(), before - 2);
}

TEST_F(WatcherTest, UnwatchingARootDropsEveryWatchBelowIt) {
    watcher->unwatch_tree(root());
    EXPECT_EQ(watcher->watch_count(), 0u);
}

}  // namespace
}  // namespace pmc::daemon

// LostRoots with an injected clock and look: a lost root is looked at once, then at most once
// per interval, and handed back once it is back.
#include "pmc/daemon/lost_roots.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "temp_dir.hpp"

namespace pmc::daemon {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class LostRootsTest : public ::testing::Test {
  protected:
    LostRoots::Clock::time_point now{};
    std::set<fs::path> present;
    int looks = 0;
    LostRoots roots{500ms, [this] { return now; },
                    [this](const fs::path& root) {
                        ++looks;
                        return present.count(root) > 0;
                    }};
};

TEST_F(LostRootsTest, ALostRootIsLookedAtOnceThenOncePerInterval) {
    EXPECT_FALSE(roots.time_to_next_check().has_value());
    roots.add("/w");
    EXPECT_EQ(roots.time_to_next_check(), LostRoots::Clock::duration::zero());
    EXPECT_TRUE(roots.take_returned().empty());
    EXPECT_EQ(looks, 1);
    now += 100ms;
    EXPECT_TRUE(roots.take_returned().empty());
    EXPECT_EQ(looks, 1) << "looked again before the interval";
    EXPECT_EQ(roots.time_to_next_check(), LostRoots::Clock::duration(400ms));
    present.insert("/w");
    now += 400ms;
    EXPECT_EQ(roots.take_returned(), (std::vector<fs::path>{"/w"}));
    EXPECT_TRUE(roots.empty());
}

TEST_F(LostRootsTest, ARootThatCouldNotBeWatchedIsTriedAgainAnIntervalLaterNotInASpin) {
    present.insert("/w");
    roots.add("/w");
    ASSERT_EQ(roots.take_returned().size(), 1u);
    roots.add("/w");  // back, but watching it failed
    EXPECT_TRUE(roots.take_returned().empty());
    EXPECT_EQ(roots.time_to_next_check(), LostRoots::Clock::duration(500ms));
    now += 500ms;
    EXPECT_EQ(roots.take_returned().size(), 1u);
}

TEST_F(LostRootsTest, AForgottenRootIsNoLongerLookedFor) {
    roots.add("/w");
    roots.forget("/w");
    EXPECT_TRUE(roots.empty());
    EXPECT_FALSE(roots.time_to_next_check().has_value());
}

using RealLostRoots = pmc::test::TempDirTest;

TEST_F(RealLostRoots, OnlyARealDirectoryIsBackNotALinkToOne) {
    LostRoots roots(0ms);
    const fs::path root = temp_path() / "root";
    roots.add(root);
    EXPECT_TRUE(roots.take_returned().empty());
    fs::create_directory(temp_path() / "elsewhere");
    fs::create_directory_symlink(temp_path() / "elsewhere", root);
    EXPECT_TRUE(roots.take_returned().empty());
    fs::remove(root);
    fs::create_directory(root);
    EXPECT_EQ(roots.take_returned(), (std::vector<fs::path>{root}));
}

}  // namespace
}  // namespace pmc::daemon

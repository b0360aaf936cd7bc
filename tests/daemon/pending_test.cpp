// The pending set: per-path coalescing and the settle rules, on an injected clock and an
// injected stat().
#include "pmc/daemon/pending.hpp"

#include <gtest/gtest.h>

#include <map>

namespace pmc::daemon {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class PendingTest : public ::testing::Test {
  protected:
    PendingTest()
        : pending(
              k_settle, [this] { return now; },
              [this](const fs::path& path) -> std::optional<FileState> {
                  const auto it = files.find(path);
                  return it == files.end() ? std::nullopt : std::optional<FileState>(it->second);
              }) {}

    static constexpr std::chrono::milliseconds k_settle{1000};

    void advance(std::chrono::milliseconds by) { now += by; }
    void write(const fs::path& path, std::uint64_t size) {
        files[path] = FileState{size, files.count(path) ? files[path].mtime_ns + 1 : 1};
    }
    std::vector<fs::path> take() { return pending.take_settled(100); }

    PendingSet::Clock::time_point now{};
    std::map<fs::path, FileState> files;
    PendingSet pending;
};

const std::vector<fs::path> k_none;

TEST_F(PendingTest, AClosedFileIsTakenAfterTheGraceNotBefore) {
    write("/w/a.obj", 10);
    pending.note_written("/w/a.obj");
    pending.note_closed("/w/a.obj");
    EXPECT_EQ(take(), k_none);
    advance(PendingSet::k_close_grace);
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/a.obj"}));
    EXPECT_TRUE(pending.empty());
}

TEST_F(PendingTest, AWrittenFileWaitsForTheSettleDelayAndIsTakenWhenItHoldsStill) {
    write("/w/a.obj", 10);
    pending.note_written("/w/a.obj");
    advance(999ms);
    EXPECT_EQ(take(), k_none);
    advance(1ms);
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/a.obj"}));
}

TEST_F(PendingTest, EventsForOnePathCoalesceIntoOneEntry) {
    for (int i = 0; i < 50; ++i) {
        write("/w/a.obj", 10 + i);
        pending.note_written("/w/a.obj");
        advance(100ms);  // every pause shorter than the settle delay
    }
    EXPECT_EQ(pending.size(), 1u);
    EXPECT_EQ(take(), k_none);
    pending.note_closed("/w/a.obj");
    advance(PendingSet::k_close_grace);
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/a.obj"}));
    EXPECT_EQ(take(), k_none);
}

TEST_F(PendingTest, WritingAgainAfterACloseRestartsTheSettleDelay) {
    write("/w/a.obj", 10);
    pending.note_closed("/w/a.obj");
    write("/w/a.obj", 20);
    pending.note_written("/w/a.obj");
    advance(PendingSet::k_close_grace);
    EXPECT_EQ(take(), k_none);
    advance(k_settle);
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/a.obj"}));
}

TEST_F(PendingTest, AChangeSeenOnlyByStatRearmsTheDelay) {
    write("/w/a.obj", 10);
    pending.note_written("/w/a.obj");
    advance(k_settle);
    write("/w/a.obj", 11);  // no event (lost in an overflow, say)
    EXPECT_EQ(take(), k_none);
    advance(k_settle - 1ms);
    EXPECT_EQ(take(), k_none);
    advance(1ms);
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/a.obj"}));
}

TEST_F(PendingTest, AVanishedFileIsDropped) {
    write("/w/a.obj", 10);
    pending.note_closed("/w/a.obj");
    files.clear();
    advance(k_settle);
    EXPECT_EQ(take(), k_none);
    EXPECT_TRUE(pending.empty());
}

TEST_F(PendingTest, ScannedFilesWaitOnlyWhenRecentlyModified) {
    write("/w/old.obj", 10);
    write("/w/new.obj", 10);
    pending.note_found("/w/old.obj", Settled::yes);
    pending.note_found("/w/new.obj", Settled::no);
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/old.obj"}));
    advance(k_settle);
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/new.obj"}));
}

TEST_F(PendingTest, AScanDoesNotOverrideWhatEventsKnow) {
    write("/w/a.obj", 10);
    pending.note_written("/w/a.obj");
    pending.note_found("/w/a.obj", Settled::yes);
    EXPECT_EQ(take(), k_none);
}

TEST_F(PendingTest, ForgettingADirectoryForgetsEverythingBelowItOnly) {
    for (const char* path : {"/w/d/a.obj", "/w/d/e/b.obj", "/w/d.obj", "/w/dd/c.obj"}) {
        write(path, 1);
        pending.note_written(path);
    }
    pending.forget("/w/d");
    EXPECT_EQ(pending.size(), 2u);
    EXPECT_TRUE(pending.contains("/w/d.obj"));
    EXPECT_TRUE(pending.contains("/w/dd/c.obj"));
}

TEST_F(PendingTest, TakesAtMostTheLimitOldestFirst) {
    for (const char* path : {"/w/c.obj", "/w/a.obj", "/w/b.obj"}) {
        write(path, 1);
        pending.note_closed(path);
        advance(1ms);
    }
    advance(PendingSet::k_close_grace);
    EXPECT_EQ(pending.take_settled(2), (std::vector<fs::path>{"/w/c.obj", "/w/a.obj"}));
    EXPECT_EQ(pending.take_settled(2), (std::vector<fs::path>{"/w/b.obj"}));
}

TEST_F(PendingTest, TellsHowLongUntilTheNextCheck) {
    EXPECT_FALSE(pending.time_to_next_check().has_value());
    write("/w/a.obj", 1);
    pending.note_written("/w/a.obj");
    EXPECT_EQ(pending.time_to_next_check(), std::optional<PendingSet::Clock::duration>(k_settle));
    advance(400ms);
    EXPECT_EQ(pending.time_to_next_check(),
              std::optional<PendingSet::Clock::duration>(k_settle - 400ms));
    advance(2s);
    EXPECT_EQ(pending.time_to_next_check(),
              std::optional<PendingSet::Clock::duration>(PendingSet::Clock::duration::zero()));
}

TEST_F(PendingTest, AZeroSettleDelayTakesFilesAtOnce) {
    pending.set_settle(0ms);
    write("/w/a.obj", 1);
    pending.note_written("/w/a.obj");
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/a.obj"}));
}

TEST_F(PendingTest, ADeferredFileIsTakenAgainAfterItsDelayUnlessItChangedMeanwhile) {
    write("/w/a.obj", 10);
    write("/w/b.obj", 10);
    pending.note_deferred("/w/a.obj", 3000ms);
    pending.note_deferred("/w/b.obj", 3000ms);
    EXPECT_EQ(pending.time_to_next_check(), PendingSet::Clock::duration(3000ms));
    advance(2999ms);
    EXPECT_EQ(take(), k_none);
    write("/w/b.obj", 11);  // written meanwhile: waits the full settle delay from the check
    advance(1ms);
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/a.obj"}));
    EXPECT_TRUE(pending.contains("/w/b.obj"));
    advance(k_settle);
    EXPECT_EQ(take(), (std::vector<fs::path>{"/w/b.obj"}));
}

}  // namespace
}  // namespace pmc::daemon

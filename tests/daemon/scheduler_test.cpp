// The scheduler with stand-in prepare and commit steps: the bounded in-flight count, the
// thread count, the single writer, and the stop flag.
#include "pmc/daemon/scheduler.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace pmc::daemon {
namespace {

using namespace std::chrono_literals;

// Counts what the scheduler does; prepare sleeps so that tasks overlap.
struct Probe {
    std::chrono::milliseconds prepare_time{20};
    std::atomic<int> preparing{0}, max_preparing{0};
    std::atomic<int> committing{0}, overlapping_commits{0};
    std::mutex mutex;
    std::condition_variable freed;
    std::set<std::thread::id> writer_threads;
    std::vector<std::string> committed;
    std::size_t max_in_flight_seen = 0;

    SchedulerHooks hooks() {
        SchedulerHooks hooks;
        hooks.prepare = [this](const storage::ArchiveRequest& request) {
            const int now = ++preparing;
            int seen = max_preparing.load();
            while (now > seen && !max_preparing.compare_exchange_weak(seen, now)) {
            }
            std::this_thread::sleep_for(prepare_time);
            --preparing;
            storage::PreparedArchive prepared;
            prepared.request = request;
            return prepared;
        };
        hooks.commit = [this](storage::PreparedArchive&& prepared) {
            if (++committing > 1) {
                ++overlapping_commits;
            }
            std::this_thread::sleep_for(1ms);
            {
                std::lock_guard lock(mutex);
                writer_threads.insert(std::this_thread::get_id());
                committed.push_back(prepared.request.name);
            }
            --committing;
        };
        hooks.slot_freed = [this] {
            std::lock_guard lock(mutex);
            freed.notify_all();
        };
        return hooks;
    }

    // Submits `count` requests as fast as capacity allows (as the daemon's loop does).
    void submit_all(Scheduler& scheduler, int count) {
        for (int i = 0; i < count; ++i) {
            std::unique_lock lock(mutex);
            ASSERT_TRUE(freed.wait_for(lock, 30s, [&] { return scheduler.has_capacity(); }));
            lock.unlock();
            storage::ArchiveRequest request;
            request.name = "mesh" + std::to_string(i);
            scheduler.submit(std::move(request));
            max_in_flight_seen = std::max(max_in_flight_seen, scheduler.in_flight());
        }
    }

    bool wait_committed(std::size_t count) {
        std::unique_lock lock(mutex);
        return freed.wait_for(lock, 30s, [&] { return committed.size() >= count; });
    }
};

TEST(SchedulerTest, KeepsInFlightWorkBoundedAndCommitsEverythingOnceOnOneWriter) {
    Probe probe;
    Scheduler scheduler({2, 4}, probe.hooks());
    probe.submit_all(scheduler, 40);
    ASSERT_TRUE(probe.wait_committed(40));

    EXPECT_LE(probe.max_in_flight_seen, 4u);
    EXPECT_LE(probe.max_preparing.load(), 2);
    EXPECT_EQ(probe.overlapping_commits.load(), 0);
    EXPECT_EQ(probe.writer_threads.size(), 1u);
    EXPECT_EQ(probe.writer_threads.count(std::this_thread::get_id()), 0u);
    std::set<std::string> names(probe.committed.begin(), probe.committed.end());
    EXPECT_EQ(names.size(), 40u);
    EXPECT_EQ(scheduler.stop(1s), Drained::yes);
    EXPECT_EQ(scheduler.in_flight(), 0u);
}

TEST(SchedulerTest, RunsAsManyTasksAtOnceAsItHasThreadsEvenBeyondTheHardware) {
    // oneTBB's default pool has one worker fewer than the hardware has threads, and the main
    // thread never joins the arena: without raising the limit, 3 threads could mean 1.
    Probe probe;
    probe.prepare_time = 100ms;
    const int threads = static_cast<int>(std::thread::hardware_concurrency()) + 1;
    Scheduler scheduler({threads, static_cast<std::size_t>(threads) * 2}, probe.hooks());
    probe.submit_all(scheduler, threads * 4);
    ASSERT_TRUE(probe.wait_committed(static_cast<std::size_t>(threads) * 4));
    EXPECT_EQ(probe.max_preparing.load(), threads);
}

TEST(SchedulerTest, StopDropsTasksNotStartedAndCommitsThoseThatFinishWithinTheGrace) {
    Probe probe;
    probe.prepare_time = 300ms;
    Scheduler scheduler({1, 4}, probe.hooks());
    probe.submit_all(scheduler, 4);
    ASSERT_TRUE([&] {
        for (int i = 0; i < 1500 && probe.preparing.load() == 0; ++i) {
            std::this_thread::sleep_for(2ms);
        }
        return probe.preparing.load() == 1;
    }());
    EXPECT_EQ(scheduler.stop(5s), Drained::yes);
    EXPECT_EQ(probe.committed.size(), 1u);
    EXPECT_EQ(scheduler.in_flight(), 0u);
}

TEST(SchedulerTest, StopAbandonsEncodesThatOutlastTheGraceAndCommitsNothingMore) {
    Probe probe;
    probe.prepare_time = 1500ms;
    {
        Scheduler scheduler({1, 2}, probe.hooks());
        probe.submit_all(scheduler, 1);
        while (probe.preparing.load() == 0) {
            std::this_thread::sleep_for(2ms);
        }
        EXPECT_EQ(scheduler.stop(50ms), Drained::no);
    }  // the destructor waits for the abandoned encode
    EXPECT_TRUE(probe.committed.empty());
}

TEST(SchedulerTest, AnExceptionInPrepareBecomesThatMeshsFailure) {
    Probe probe;
    SchedulerHooks hooks = probe.hooks();
    hooks.prepare = [](const storage::ArchiveRequest&) -> storage::PreparedArchive {
        throw std::runtime_error("out of memory, say");
    };
    std::vector<storage::PreparedArchive> results;
    hooks.commit = [&](storage::PreparedArchive&& prepared) {
        std::lock_guard lock(probe.mutex);
        results.push_back(std::move(prepared));
    };
    Scheduler scheduler({1, 1}, std::move(hooks));
    storage::ArchiveRequest request;
    request.source = "/w/a.obj";
    request.name = "a";
    scheduler.submit(request);
    {
        std::unique_lock lock(probe.mutex);
        EXPECT_TRUE(probe.freed.wait_for(lock, 30s, [&] { return !results.empty(); }));
    }
    EXPECT_EQ(scheduler.stop(1s), Drained::yes);
    ASSERT_EQ(results.size(), 1u);
    EXPECT_TRUE(results[0].failed());
    ASSERT_TRUE(results[0].error.has_value());
    EXPECT_EQ(results[0].error->message, "/w/a.obj: out of memory, say");
}

}  // namespace
}  // namespace pmc::daemon

#pragma once
// Parallel archiving with bounded memory and a single catalog writer.
//
//   submit() --> oneTBB task in a task_arena of `threads` slots: prepare (read, validate, encode,
//                Draco size; one mesh per task, each mesh's encode serial)
//            --> bounded queue --> the writer thread: commit (stream store, then catalog row)
//
// In flight = submitted and not yet committed (read, encoded or queued for the writer). It never
// exceeds max_in_flight: the caller asks has_capacity() before submit() and otherwise leaves the
// work in the pending set, so memory stays bounded whatever is dropped into the watched folders.
// Only the writer thread calls `commit`, one item at a time, so SQLite has one writer.
//
// Shutdown has one stop flag: stop() sets it; tasks that have not started are dropped; tasks
// already encoding are given `grace` to finish and are committed if they do; after that the
// writer commits nothing more. Work dropped or abandoned was never written, so the catalog and
// the store stay consistent (a commit is a transaction, see Archiver::commit).
//
// Thread-safety: submit(), has_capacity(), in_flight() and stop() are for one owning thread.

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>

#include "pmc/storage/archiver.hpp"

namespace pmc::daemon {

struct SchedulerOptions {
    int threads = 1;                // prepare tasks running at once
    std::size_t max_in_flight = 2;  // see above; at least 1
};

struct SchedulerHooks {
    // The heavy, pure step; runs on oneTBB worker threads, many at once. Must not throw.
    std::function<storage::PreparedArchive(const storage::ArchiveRequest&)> prepare;
    // The single-writer step; runs on the writer thread only, one item at a time.
    std::function<void(storage::PreparedArchive&&)> commit;
    // Called each time an in-flight slot frees up (on the writer thread, or on a worker for a
    // task dropped by stop()); may be empty. Must be cheap and thread-safe.
    std::function<void()> slot_freed;
};

enum class Drained {
    yes,  // every task ended: the scheduler can be destroyed
    no,   // some encodes are still running after the grace: the process should exit without
          // destroying the scheduler (its destructor would wait for them)
};

class Scheduler {
  public:
    Scheduler(SchedulerOptions options, SchedulerHooks hooks);
    // Stops if stop() was not called (waiting for running encodes), then waits for every task.
    ~Scheduler();
    Scheduler(const Scheduler&) = delete;
    Scheduler& operator=(const Scheduler&) = delete;

    bool has_capacity() const { return in_flight() < options().max_in_flight; }
    std::size_t in_flight() const;
    const SchedulerOptions& options() const;

    // Precondition: has_capacity() and stop() not called.
    void submit(storage::ArchiveRequest request);

    // Raises the stop flag and waits up to `grace` for running encodes (see above).
    Drained stop(std::chrono::milliseconds grace);

  private:
    struct Impl;  // keeps oneTBB out of this header
    std::unique_ptr<Impl> m_impl;
};

}  // namespace pmc::daemon

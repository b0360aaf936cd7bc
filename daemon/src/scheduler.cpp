#include "pmc/daemon/scheduler.hpp"

#include <oneapi/tbb/concurrent_queue.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <atomic>
#include <cassert>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

namespace pmc::daemon {

struct Scheduler::Impl {
    Impl(SchedulerOptions options_, SchedulerHooks hooks_)
        : options(options_),
          hooks(std::move(hooks_)),
          // The main thread never works in the arena (it runs the event loop), so the arena
          // reserves no slot for it, and the process-wide worker pool must hold `threads`
          // workers even where that exceeds the hardware's count minus one (oneTBB's default).
          parallelism(tbb::global_control::max_allowed_parallelism,
                      static_cast<std::size_t>(options.threads) + 1),
          arena(options.threads, 0) {
        // Never full: at most max_in_flight results exist, plus the writer's stop sentinel.
        results.set_capacity(static_cast<std::ptrdiff_t>(options.max_in_flight) + 1);
    }

    void run_task(const storage::ArchiveRequest& request);
    void writer_loop();
    void release_slot();
    storage::PreparedArchive prepare_safely(const storage::ArchiveRequest& request);

    SchedulerOptions options;
    SchedulerHooks hooks;
    tbb::global_control parallelism;
    tbb::task_arena arena;
    tbb::task_group group;
    // nullopt is the writer's stop sentinel.
    tbb::concurrent_bounded_queue<std::optional<storage::PreparedArchive>> results;
    std::atomic<std::size_t> in_flight{0};

    std::mutex mutex;  // guards stopping and running together, so stop() cannot miss a task
    std::condition_variable task_ended;
    bool stopping = false;     // the one stop flag
    std::size_t running = 0;   // tasks between their start and their result's push
    bool stop_called = false;  // owner thread only
    std::thread writer;
};

storage::PreparedArchive Scheduler::Impl::prepare_safely(const storage::ArchiveRequest& request) {
    // prepare_archive() reports bad meshes as values; an exception here is out of memory or a
    // bug, and still must not take the daemon down: it becomes this mesh's failure.
    try {
        return hooks.prepare(request);
    } catch (const std::exception& e) {
        storage::PreparedArchive failed;
        failed.request = request;
        failed.error = make_error(ErrorCode::internal, request.source.string() + ": " + e.what());
        return failed;
    }
}

void Scheduler::Impl::run_task(const storage::ArchiveRequest& request) {
    {
        std::lock_guard lock(mutex);
        if (stopping) {
            release_slot();
            return;
        }
        ++running;
    }
    // Isolated: while the encode waits for its own distortion job (tbb_concurrency.hpp), this
    // thread may run that job, never another mesh's task.
    results.push(tbb::this_task_arena::isolate([&] { return prepare_safely(request); }));
    {
        std::lock_guard lock(mutex);
        --running;
    }
    task_ended.notify_all();
}

void Scheduler::Impl::release_slot() {
    in_flight.fetch_sub(1);
    if (hooks.slot_freed) {
        hooks.slot_freed();
    }
}

void Scheduler::Impl::writer_loop() {
    for (;;) {
        std::optional<storage::PreparedArchive> prepared;
        results.pop(prepared);
        if (!prepared) {
            return;  // results pushed after the sentinel belong to abandoned work
        }
        hooks.commit(std::move(*prepared));
        release_slot();
    }
}

Scheduler::Scheduler(SchedulerOptions options, SchedulerHooks hooks) {
    assert(options.threads >= 1 && options.max_in_flight >= 1);
    m_impl = std::make_unique<Impl>(options, std::move(hooks));
    m_impl->writer = std::thread([impl = m_impl.get()] { impl->writer_loop(); });
}

Scheduler::~Scheduler() {
    if (!m_impl->stop_called) {
        stop(std::chrono::milliseconds::max());
    }
    m_impl->arena.execute([this] { m_impl->group.wait(); });
}

std::size_t Scheduler::in_flight() const {
    return m_impl->in_flight.load();
}

const SchedulerOptions& Scheduler::options() const {
    return m_impl->options;
}

void Scheduler::submit(storage::ArchiveRequest request) {
    assert(has_capacity() && !m_impl->stop_called);
    m_impl->in_flight.fetch_add(1);
    Impl* impl = m_impl.get();
    impl->arena.execute([impl, request = std::move(request)]() mutable {
        impl->group.run([impl, request = std::move(request)] { impl->run_task(request); });
    });
}

Drained Scheduler::stop(std::chrono::milliseconds grace) {
    Impl& impl = *m_impl;
    assert(!impl.stop_called);
    impl.stop_called = true;
    bool drained = false;
    {
        std::unique_lock lock(impl.mutex);
        impl.stopping = true;
        const auto done = [&] { return impl.running == 0; };
        if (grace == std::chrono::milliseconds::max()) {
            impl.task_ended.wait(lock, done);
            drained = true;
        } else {
            drained = impl.task_ended.wait_for(lock, grace, done);
        }
    }
    // Everything pushed before the sentinel is committed; nothing after it.
    impl.results.push(std::nullopt);
    impl.writer.join();
    if (!drained) {
        return Drained::no;
    }
    impl.arena.execute([&impl] { impl.group.wait(); });  // only tasks that drop themselves left
    return Drained::yes;
}

}  // namespace pmc::daemon

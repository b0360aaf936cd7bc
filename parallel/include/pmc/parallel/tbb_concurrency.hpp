#pragma once
// codec::Concurrency on oneTBB's thread pool: the encoder's distortion measurement runs on the
// pool's idle threads while the encoder decimates (concurrency.hpp). Stateless and
// thread-safe: one instance serves every encode of a process, each job with a task group of
// its own. Where every pool thread is busy (pmcd encoding one mesh per thread), a job runs on
// the encoder's own thread when it waits for it, as it would without a Concurrency.
// A caller inside a TBB task isolates the encode (tbb::this_task_arena::isolate), or a thread
// waiting for its job could meanwhile run an unrelated task of the pool: another mesh's whole
// encode, in the middle of this one.

#include "pmc/codec/concurrency.hpp"

namespace pmc::parallel {

class TbbConcurrency final : public codec::Concurrency {
  public:
    std::unique_ptr<Job> start(std::function<void()> task) override;
    void for_each(std::size_t count, const std::function<void(std::size_t)>& body) override;
};

// The process's instance.
TbbConcurrency& tbb_concurrency();

// The threads a command lets its encodes use (pmc encode --threads): 0, every core the process
// may run on; 1, none but the caller's (concurrency() is null: the measurement runs between
// the decimation's steps); N, the pool capped at N threads while this object lives.
class EncodeThreads {
  public:
    explicit EncodeThreads(unsigned threads);
    ~EncodeThreads();
    EncodeThreads(const EncodeThreads&) = delete;
    EncodeThreads& operator=(const EncodeThreads&) = delete;

    codec::Concurrency* concurrency() const { return m_concurrency; }

  private:
    struct Cap;
    std::unique_ptr<Cap> m_cap;
    codec::Concurrency* m_concurrency = nullptr;
};

}  // namespace pmc::parallel

#include "pmc/parallel/tbb_concurrency.hpp"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_group.h>

#include <memory>
#include <utility>

namespace pmc::parallel {
namespace {

class TbbJob final : public codec::Concurrency::Job {
  public:
    explicit TbbJob(std::function<void()> task) { m_group->run(std::move(task)); }

    ~TbbJob() override {
        if (m_joined)
            return;
        try {
            m_group->wait();  // a task group must be waited for before it is destroyed
        } catch (...) {
            // Dropped, as the contract says: the encode this job served has already failed.
        }
    }

    void join() override {
        m_joined = true;
        m_group->wait();  // rethrows what the task threw
    }

  private:
    // Held by pointer: a task group's destructor may throw (when not waited for), which a
    // member's would make this destructor do too; this one waits first, so it never does.
    std::unique_ptr<tbb::task_group> m_group = std::make_unique<tbb::task_group>();
    bool m_joined = false;
};

}  // namespace

std::unique_ptr<codec::Concurrency::Job> TbbConcurrency::start(std::function<void()> task) {
    return std::make_unique<TbbJob>(std::move(task));
}

void TbbConcurrency::for_each(std::size_t count, const std::function<void(std::size_t)>& body) {
    tbb::parallel_for(std::size_t{0}, count, [&body](std::size_t i) { body(i); });
}

TbbConcurrency& tbb_concurrency() {
    static TbbConcurrency instance;
    return instance;
}

struct EncodeThreads::Cap {
    tbb::global_control control;
};

EncodeThreads::EncodeThreads(unsigned threads) {
    if (threads == 1)
        return;
    if (threads > 1) {
        m_cap = std::make_unique<Cap>(
            Cap{tbb::global_control(tbb::global_control::max_allowed_parallelism, threads)});
    }
    m_concurrency = &tbb_concurrency();
}

EncodeThreads::~EncodeThreads() = default;

}  // namespace pmc::parallel

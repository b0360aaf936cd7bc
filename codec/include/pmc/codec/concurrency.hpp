#pragma once
// How the encoder may run work beside its own thread. The codec starts no threads (it also
// builds for the browser): a caller with a thread pool passes a Concurrency in EncodeOptions,
// and the encoder measures each LOD's distortion (distance.hpp) on it while it decimates the
// next LOD, then measures the distances back to the input in parallel. The decimation itself
// stays serial. Streams and figures are the same bytes whether the work runs concurrently or
// not, and in whatever order the pool runs it.

#include <cstddef>
#include <functional>
#include <memory>

namespace pmc::codec {

class Concurrency {
  public:
    // A started task. join() returns once the task has run, rethrowing what it threw; the
    // destructor of a job not joined waits for it and drops what it threw.
    class Job {
      public:
        virtual ~Job() = default;
        virtual void join() = 0;
    };

    virtual ~Concurrency() = default;

    // Starts `task`, which may run on another thread, concurrently with the caller.
    virtual std::unique_ptr<Job> start(std::function<void()> task) = 0;

    // Calls body(i) for every i in [0, count), possibly concurrently and in any order; returns
    // once every call has, rethrowing what one threw. May be called from a started task.
    virtual void for_each(std::size_t count, const std::function<void(std::size_t)>& body) = 0;
};

}  // namespace pmc::codec

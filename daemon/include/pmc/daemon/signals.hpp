#pragma once
// Signals as events: SIGTERM, SIGINT and SIGHUP are blocked in every thread and read from a
// signalfd by the main loop, so no work ever runs in a signal handler.

#include <vector>

#include "pmc/codec/status.hpp"

namespace pmc::daemon {

// Blocks SIGTERM, SIGINT and SIGHUP in the calling thread. Call it first in main(), before any
// thread exists: threads inherit the mask, so the signals stay pending for the signalfd.
void block_daemon_signals();

class SignalReader {
  public:
    // io_error when the signalfd cannot be created.
    static Result<SignalReader> open();

    SignalReader(SignalReader&& other) noexcept;
    SignalReader& operator=(SignalReader&&) = delete;
    SignalReader(const SignalReader&) = delete;
    SignalReader& operator=(const SignalReader&) = delete;
    ~SignalReader();

    int descriptor() const { return m_fd; }
    // The signals received since the last call, in order; never blocks.
    std::vector<int> read_signals();

  private:
    explicit SignalReader(int fd) : m_fd(fd) {}
    int m_fd = -1;
};

}  // namespace pmc::daemon

#pragma once
// The daemon's main loop: one thread that owns the watcher, the scanner, the pending set and
// the scheduler, and waits in poll() on four descriptors (signals, inotify, "a slot freed" from
// the scheduler, nothing else) with a timeout from the pending set's next settle check.
//
//   start-up:   open catalog + store (writer), remove orphaned stream files, watch every root,
//               then scan every root (watch first, so nothing slips between scan and watch)
//   loop:       signals -> stop / reload; events -> pending; settled -> unchanged? skip : submit
//   --once:     no watcher; ends when the scans are done and nothing is pending or in flight
//   shutdown:   STOPPING=1, scheduler.stop(k_shutdown_grace)
//
// SIGHUP re-reads the config file and applies: watched directories (added ones are watched and
// scanned, removed ones forgotten), bits, draco_baseline, exact_positions, settle_ms, log_level,
// and threads (the scheduler is rebuilt once its in-flight work has drained). db and store need
// a restart.

#include <chrono>
#include <memory>
#include <stdexcept>

#include "pmc/daemon/config.hpp"
#include "pmc/daemon/scheduler.hpp"

namespace pmc::daemon {

// The daemon cannot work at all (catalog not writable, inotify unavailable...): exit status 1.
class StartupError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Encodes still running this long after SIGTERM are abandoned (see Scheduler::stop).
inline constexpr std::chrono::milliseconds k_shutdown_grace{2000};

struct RunResult {
    // 0: everything archived (or, watching, a clean stop); 2 (--once): some meshes recorded as
    // failed, or skipped because their path gives no valid catalog name; 1: the daemon could
    // not do its work (a store or catalog error, such as a full disk, or --once stopped by a
    // signal before the batch was done).
    int exit_code = 0;
    // Drained::no: encodes were abandoned; the caller must exit the process at once, without
    // destroying the Daemon (std::_Exit), which is safe: nothing of theirs was written.
    Drained drained = Drained::yes;
};

class Daemon {
  public:
    // Opens the archive and sets up watching. `flags` are kept to re-resolve the configuration
    // on SIGHUP. Throws StartupError.
    Daemon(Config config, Settings flags);
    ~Daemon();
    Daemon(const Daemon&) = delete;
    Daemon& operator=(const Daemon&) = delete;

    RunResult run();

  private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace pmc::daemon

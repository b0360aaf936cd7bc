#pragma once
// Full scans: at start-up (files that appeared or changed while pmcd was down), after an inotify
// overflow (events were lost) and for a directory that appeared (files may predate its watch).
// A scan walks a tree and reconciles each mesh file with the catalog: unchanged ones (same
// size, mtime and content hash as the last attempt; see Archiver::is_unchanged) are skipped,
// the others are queued in the pending set. Scans run in steps of a bounded number of entries
// so the daemon's main loop keeps answering signals and events during a long one.
// Not thread-safe: the main loop owns it. Never modifies anything it walks.

#include <chrono>
#include <cstddef>
#include <deque>
#include <filesystem>
#include <functional>
#include <optional>

#include "pmc/daemon/pending.hpp"

namespace pmc::daemon {

// True for .off, .obj and .ply, in any letter case.
bool is_mesh_path(const std::filesystem::path& path);

struct ScanCounts {
    std::size_t mesh_files = 0;
    std::size_t unchanged = 0;
    std::size_t queued = 0;
    std::size_t unreadable = 0;  // directories that could not be listed
};

class Scanner {
  public:
    // Whether the catalog already holds this file unchanged.
    using IsUnchanged = std::function<bool(const std::filesystem::path&)>;
    // A file to archive, with whether its mtime is older than the settle delay.
    using Queue = std::function<void(const std::filesystem::path&, Settled)>;

    Scanner(IsUnchanged is_unchanged, Queue queue);

    void set_settle(std::chrono::milliseconds settle) { m_settle = settle; }

    // Schedules a scan of `dir` and everything below it (after those already scheduled).
    void add(const std::filesystem::path& dir);
    // Drops scheduled and running scans of trees at or below `dir`.
    void cancel(const std::filesystem::path& dir);

    // Visits up to `budget` directory entries; returns true while work remains.
    bool step(std::size_t budget);
    bool idle() const { return !m_current && m_queued.empty(); }

    // Totals over every scan since construction.
    const ScanCounts& counts() const { return m_counts; }

  private:
    struct Walk {
        std::filesystem::path root;
        std::filesystem::recursive_directory_iterator it;
        ScanCounts counts;
    };

    bool start_next();
    void visit(const std::filesystem::directory_entry& entry, Walk& walk);
    void finish(Walk& walk);

    IsUnchanged m_is_unchanged;
    Queue m_queue;
    std::chrono::milliseconds m_settle{0};
    std::deque<std::filesystem::path> m_queued;
    std::optional<Walk> m_current;
    ScanCounts m_counts;
};

}  // namespace pmc::daemon

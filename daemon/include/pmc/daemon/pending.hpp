#pragma once
// The pending set: files that changed and wait to be archived, one entry per path however many
// events arrive for it (events coalesce), each taken only once it has settled:
//   - closed after writing, or moved in complete (a settle signal), and quiet for a short grace
//     since (so a close followed at once by more writing is not taken half-way); or
//   - unchanged (size and mtime, by stat()) for the settle delay, whatever the events said:
//     this covers files found by a scan and writers that never close.
// A file that vanishes is dropped. Time and stat() are injected so tests can drive both.
// Not thread-safe: the daemon's main loop owns it.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace pmc::daemon {

struct FileState {
    std::uint64_t size = 0;
    std::int64_t mtime_ns = 0;
    bool operator==(const FileState&) const = default;
};

// What a scan knows about a file it found: whether its mtime is already older than the settle
// delay (nothing has written to it for that long).
enum class Settled { yes, no };

class PendingSet {
  public:
    using Clock = std::chrono::steady_clock;
    using Now = std::function<Clock::time_point()>;
    // stat() of a path; nullopt when it no longer exists (or is not a regular file).
    using Probe = std::function<std::optional<FileState>(const std::filesystem::path&)>;

    // The grace after a settle signal: long enough to coalesce a close with an immediate
    // reopen, short enough not to be noticed. Never more than the settle delay.
    static constexpr std::chrono::milliseconds k_close_grace{50};

    PendingSet(std::chrono::milliseconds settle, Now now, Probe probe);
    // The real clock and stat().
    explicit PendingSet(std::chrono::milliseconds settle);

    void set_settle(std::chrono::milliseconds settle) { m_settle = settle; }
    std::chrono::milliseconds settle() const { return m_settle; }

    // A write is in progress (created, modified): restarts the settle delay.
    void note_written(const std::filesystem::path& path);
    // Closed after writing or moved in: taken after the close grace unless written again.
    void note_closed(const std::filesystem::path& path);
    // Found by a scan. An entry that events already track is left as it is.
    void note_found(const std::filesystem::path& path, Settled settled);
    // Claimed by another worker (storage/claims.hpp): taken again once `delay` has passed, if
    // unchanged then; events for it meanwhile restart the settle delay as for any file.
    void note_deferred(const std::filesystem::path& path, Clock::duration delay);
    // Deleted or moved away: forgets the path and everything below it (a removed directory).
    void forget(const std::filesystem::path& path);

    // Up to `limit` settled paths, removed from the set, oldest deadline first.
    std::vector<std::filesystem::path> take_settled(std::size_t limit);

    // How long until take_settled() may return something (zero when it already may); nullopt
    // when the set is empty.
    std::optional<Clock::duration> time_to_next_check() const;

    std::size_t size() const { return m_entries.size(); }
    bool empty() const { return m_entries.empty(); }
    bool contains(const std::filesystem::path& path) const { return m_entries.count(path) > 0; }

  private:
    struct Entry {
        Clock::time_point last_change;
        std::optional<FileState> state;  // at last_change
        bool signalled = false;          // closed or moved in since the last write
    };

    void track(const std::filesystem::path& path, bool signalled, Clock::time_point when);
    std::chrono::milliseconds grace() const { return std::min(m_settle, k_close_grace); }
    Clock::time_point deadline(const Entry& entry) const {
        return entry.last_change + (entry.signalled ? grace() : m_settle);
    }

    std::chrono::milliseconds m_settle;
    Now m_now;
    Probe m_probe;
    std::map<std::filesystem::path, Entry> m_entries;
};

// stat() of a regular file (symbolic links are not followed); nullopt otherwise.
std::optional<FileState> probe_file(const std::filesystem::path& path);

}  // namespace pmc::daemon

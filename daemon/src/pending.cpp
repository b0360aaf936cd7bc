#include "pmc/daemon/pending.hpp"

#include "pmc/io/file.hpp"

#include <algorithm>
#include <utility>

namespace pmc::daemon {
namespace fs = std::filesystem;

std::optional<FileState> probe_file(const fs::path& path) {
    const Result<io::FileInfo> info = io::regular_file_info(path);
    if (!info.ok()) {
        return std::nullopt;
    }
    return FileState{info->size, info->mtime_ns};
}

PendingSet::PendingSet(std::chrono::milliseconds settle, Now now, Probe probe)
    : m_settle(settle), m_now(std::move(now)), m_probe(std::move(probe)) {}

PendingSet::PendingSet(std::chrono::milliseconds settle)
    : PendingSet(
          settle, [] { return Clock::now(); }, probe_file) {}

void PendingSet::track(const fs::path& path, bool signalled, Clock::time_point when) {
    Entry& entry = m_entries[path];
    entry.last_change = when;
    entry.state = m_probe(path);
    entry.signalled = signalled;
}

void PendingSet::note_written(const fs::path& path) {
    track(path, false, m_now());
}

void PendingSet::note_closed(const fs::path& path) {
    track(path, true, m_now());
}

void PendingSet::note_deferred(const fs::path& path, Clock::duration delay) {
    // A signalled entry's deadline is its last change plus the grace.
    track(path, true, m_now() + std::max(delay, Clock::duration::zero()) - grace());
}

void PendingSet::note_found(const fs::path& path, Settled settled) {
    if (contains(path)) {
        return;
    }
    // A file whose mtime is older than the settle delay has been quiet for that long already:
    // it only has to be unchanged at the check (after the grace), like a closed one.
    const Clock::time_point now = m_now();
    if (settled == Settled::yes) {
        track(path, true, now - grace());
    } else {
        track(path, false, now);
    }
}

void PendingSet::forget(const fs::path& path) {
    for (auto it = m_entries.lower_bound(path); it != m_entries.end();) {
        if (!io::is_within(it->first, path)) {
            break;  // entries below `path` sort right after it
        }
        it = m_entries.erase(it);
    }
}

std::vector<fs::path> PendingSet::take_settled(std::size_t limit) {
    const Clock::time_point now = m_now();
    std::vector<std::pair<Clock::time_point, fs::path>> due;
    for (const auto& [path, entry] : m_entries) {
        if (deadline(entry) <= now) {
            due.emplace_back(deadline(entry), path);
        }
    }
    std::sort(due.begin(), due.end());

    std::vector<fs::path> settled;
    for (const auto& [when, path] : due) {
        if (settled.size() >= limit) {
            break;
        }
        Entry& entry = m_entries.at(path);
        const std::optional<FileState> state = m_probe(path);
        if (!state) {
            m_entries.erase(path);  // gone (or no longer a regular file)
        } else if (state != entry.state) {
            // Changed with no event telling us (or since the event): wait the full delay again.
            entry = Entry{now, state, false};
        } else {
            settled.push_back(path);
            m_entries.erase(path);
        }
    }
    return settled;
}

std::optional<PendingSet::Clock::duration> PendingSet::time_to_next_check() const {
    if (m_entries.empty()) {
        return std::nullopt;
    }
    Clock::time_point next = Clock::time_point::max();
    for (const auto& [path, entry] : m_entries) {
        next = std::min(next, deadline(entry));
    }
    return std::max(Clock::duration::zero(), next - m_now());
}

}  // namespace pmc::daemon

#include "pmc/daemon/lost_roots.hpp"

#include <algorithm>
#include <system_error>
#include <utility>

namespace pmc::daemon {

namespace {

bool is_real_directory(const std::filesystem::path& path) {
    std::error_code ec;
    return std::filesystem::symlink_status(path, ec).type() ==
           std::filesystem::file_type::directory;
}

}  // namespace

LostRoots::LostRoots(std::chrono::milliseconds interval, Now now, IsBack is_back)
    : m_interval(interval), m_now(std::move(now)), m_is_back(std::move(is_back)) {}

LostRoots::LostRoots(std::chrono::milliseconds interval)
    : LostRoots(
          interval, [] { return Clock::now(); }, is_real_directory) {}

void LostRoots::add(const std::filesystem::path& root) {
    // The first look at once (it may be back already), unless a look was just made: a root that
    // came back but could not be watched is tried again an interval later, not in a spin.
    if (m_roots.empty())
        m_next_look = std::max(m_next_look, m_now());
    m_roots.insert(root);
}

std::vector<std::filesystem::path> LostRoots::take_returned() {
    std::vector<std::filesystem::path> returned;
    const Clock::time_point now = m_now();
    if (m_roots.empty() || now < m_next_look)
        return returned;
    m_next_look = now + m_interval;
    for (auto it = m_roots.begin(); it != m_roots.end();) {
        if (m_is_back(*it)) {
            returned.push_back(*it);
            it = m_roots.erase(it);
        } else {
            ++it;
        }
    }
    return returned;
}

std::optional<LostRoots::Clock::duration> LostRoots::time_to_next_check() const {
    if (m_roots.empty())
        return std::nullopt;
    return std::max(Clock::duration::zero(), m_next_look - m_now());
}

}  // namespace pmc::daemon

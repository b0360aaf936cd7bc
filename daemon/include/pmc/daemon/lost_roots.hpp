#pragma once
// Watched directories that were deleted or moved away. The kernel drops a watch together with
// its directory, and a directory made again under the same path is a new one that nothing
// watches: so the daemon keeps each lost root here, looks at it at most once per interval (one
// lstat), and once it is a directory again (not a symbolic link to one) watches and scans it
// anew. Time and the look are injected so tests can drive both.
// Not thread-safe: the daemon's main loop owns it.

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <set>
#include <vector>

namespace pmc::daemon {

class LostRoots {
  public:
    using Clock = std::chrono::steady_clock;
    using Now = std::function<Clock::time_point()>;
    // Whether a lost root is back: a real directory at its path.
    using IsBack = std::function<bool(const std::filesystem::path&)>;

    static constexpr std::chrono::milliseconds k_default_interval{500};

    LostRoots(std::chrono::milliseconds interval, Now now, IsBack is_back);
    // The real clock; back = lstat() says directory.
    explicit LostRoots(std::chrono::milliseconds interval = k_default_interval);

    // Looked at once when nothing was lost before (unless a look was made less than an interval
    // ago), else at the next look.
    void add(const std::filesystem::path& root);
    // No longer wanted (a reload removed it from the configuration).
    void forget(const std::filesystem::path& root) { m_roots.erase(root); }

    // The lost roots that are back, removed from the set. Looks only when an interval has
    // passed since the last look; empty otherwise.
    std::vector<std::filesystem::path> take_returned();

    // How long until take_returned() looks again; nullopt when nothing is lost.
    std::optional<Clock::duration> time_to_next_check() const;

    bool empty() const { return m_roots.empty(); }
    bool contains(const std::filesystem::path& root) const { return m_roots.count(root) > 0; }

  private:
    std::chrono::milliseconds m_interval;
    Now m_now;
    IsBack m_is_back;
    std::set<std::filesystem::path> m_roots;
    Clock::time_point m_next_look{};
};

}  // namespace pmc::daemon

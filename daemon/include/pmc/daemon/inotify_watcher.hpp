#pragma once
// The Linux watcher: one inotify instance, one watch per directory, recursively. Files are
// reported as written (IN_CREATE, IN_MODIFY), closed (IN_CLOSE_WRITE), moved in (IN_MOVED_TO)
// or removed (IN_DELETE, IN_MOVED_FROM); directories created or moved in are watched at once
// (with everything below them) and reported as directory_added; IN_Q_OVERFLOW becomes an
// overflow event. Not thread-safe: one thread owns it (the daemon's main loop).

#include <filesystem>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "pmc/daemon/watcher.hpp"

namespace pmc::daemon {

class InotifyWatcher final : public Watcher {
  public:
    // io_error when inotify cannot be initialized (e.g. the per-user instance limit).
    static Result<std::unique_ptr<InotifyWatcher>> create();

    ~InotifyWatcher() override;
    InotifyWatcher(const InotifyWatcher&) = delete;
    InotifyWatcher& operator=(const InotifyWatcher&) = delete;

    Status watch_tree(const std::filesystem::path& root) override;
    void unwatch_tree(const std::filesystem::path& root) override;
    int descriptor() const override { return m_fd; }
    Result<std::vector<WatchEvent>> read_events() override;

    std::size_t watch_count() const { return m_paths.size(); }

  private:
    explicit InotifyWatcher(int fd) : m_fd(fd) {}

    Status add_directory(const std::filesystem::path& dir);
    void add_subtree(const std::filesystem::path& dir);
    void remove_subtree(const std::filesystem::path& dir);
    void handle(int wd, std::uint32_t mask, const char* name, std::vector<WatchEvent>& out);

    int m_fd = -1;
    std::unordered_map<int, std::filesystem::path> m_paths;  // watch descriptor -> directory
    std::vector<std::filesystem::path> m_roots;
};

}  // namespace pmc::daemon

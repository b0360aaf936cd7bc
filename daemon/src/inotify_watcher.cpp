#include "pmc/daemon/inotify_watcher.hpp"

#include <spdlog/spdlog.h>

#include <sys/inotify.h>
#include <unistd.h>
#include "pmc/io/file.hpp"
#include "pmc/io/printable.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace pmc::daemon {
namespace fs = std::filesystem;

namespace {

// Everything a directory's watch asks for. IN_DONT_FOLLOW and IN_ONLYDIR: a symbolic link put
// where a directory was is never followed out of the tree. IN_EXCL_UNLINK: no events for files
// already unlinked but still open.
constexpr std::uint32_t k_directory_mask =
    IN_CREATE | IN_MODIFY | IN_CLOSE_WRITE | IN_MOVED_TO | IN_MOVED_FROM | IN_DELETE |
    IN_DELETE_SELF | IN_MOVE_SELF | IN_ONLYDIR | IN_DONT_FOLLOW | IN_EXCL_UNLINK;

Error errno_error(const std::string& what) {
    return make_error(ErrorCode::io_error, what + ": " + std::strerror(errno));
}

}  // namespace

Result<std::unique_ptr<InotifyWatcher>> InotifyWatcher::create() {
    const int fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (fd < 0) {
        return errno_error("inotify_init1");
    }
    return std::unique_ptr<InotifyWatcher>(new InotifyWatcher(fd));
}

InotifyWatcher::~InotifyWatcher() {
    if (m_fd >= 0) {
        ::close(m_fd);
    }
}

Status InotifyWatcher::add_directory(const fs::path& dir) {
    const int wd = inotify_add_watch(m_fd, dir.c_str(), k_directory_mask);
    if (wd < 0) {
        return errno_error("cannot watch " + dir.string() +
                           (errno == ENOSPC ? " (raise fs.inotify.max_user_watches)" : ""));
    }
    m_paths[wd] = dir;
    return {};
}

// Watches `dir` and every directory below it. Directories created inside `dir` before its
// watch existed are found by the walk; those created after raise their own events. Both may
// happen for the same directory, which is harmless (inotify returns the same descriptor).
void InotifyWatcher::add_subtree(const fs::path& dir) {
    if (Status added = add_directory(dir); !added) {
        spdlog::warn("{}", io::printable(added.error().message));
        return;
    }
    std::error_code ec;
    fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
    for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (it->symlink_status(ec).type() != fs::file_type::directory) {
            continue;
        }
        if (Status added = add_directory(it->path()); !added) {
            spdlog::warn("{}", io::printable(added.error().message));
            it.disable_recursion_pending();
        }
    }
    if (ec && ec != std::errc::no_such_file_or_directory) {
        spdlog::warn("cannot list {}: {}", io::printable(dir.native()), ec.message());
    }
}

void InotifyWatcher::remove_subtree(const fs::path& dir) {
    for (auto it = m_paths.begin(); it != m_paths.end();) {
        if (io::is_within(it->second, dir)) {
            inotify_rm_watch(m_fd, it->first);  // EINVAL when the kernel already dropped it
            it = m_paths.erase(it);
        } else {
            ++it;
        }
    }
}

Status InotifyWatcher::watch_tree(const fs::path& root) {
    PMC_TRY(add_directory(root));
    if (std::find(m_roots.begin(), m_roots.end(), root) == m_roots.end()) {
        m_roots.push_back(root);
    }
    add_subtree(root);
    return {};
}

void InotifyWatcher::unwatch_tree(const fs::path& root) {
    remove_subtree(root);
    m_roots.erase(std::remove(m_roots.begin(), m_roots.end(), root), m_roots.end());
}

void InotifyWatcher::handle(int wd, std::uint32_t mask, const char* name,
                            std::vector<WatchEvent>& out) {
    if (mask & IN_Q_OVERFLOW) {
        out.push_back({WatchEventKind::overflow, {}});
        return;
    }
    const auto found = m_paths.find(wd);
    if (found == m_paths.end()) {
        return;  // a watch removed a moment ago: its last events are stale
    }
    const fs::path dir = found->second;
    if (mask & IN_IGNORED) {
        m_paths.erase(found);
        return;
    }
    if (mask & (IN_DELETE_SELF | IN_MOVE_SELF)) {
        // A subdirectory's removal is reported by its parent; only a root's matters here.
        if (std::find(m_roots.begin(), m_roots.end(), dir) != m_roots.end()) {
            out.push_back({WatchEventKind::root_lost, dir});
            remove_subtree(dir);
        }
        return;
    }
    if (name == nullptr || *name == '\0') {
        return;
    }
    const fs::path path = dir / name;
    if (mask & IN_ISDIR) {
        if (mask & (IN_CREATE | IN_MOVED_TO)) {
            add_subtree(path);
            out.push_back({WatchEventKind::directory_added, path});
        } else if (mask & (IN_DELETE | IN_MOVED_FROM)) {
            remove_subtree(path);
            out.push_back({WatchEventKind::removed, path});
        }
        return;
    }
    if (mask & (IN_DELETE | IN_MOVED_FROM)) {
        out.push_back({WatchEventKind::removed, path});
    } else if (mask & IN_MOVED_TO) {
        out.push_back({WatchEventKind::moved_in, path});
    } else if (mask & IN_CLOSE_WRITE) {
        out.push_back({WatchEventKind::closed, path});
    } else if (mask & (IN_CREATE | IN_MODIFY)) {
        out.push_back({WatchEventKind::written, path});
    }
}

Result<std::vector<WatchEvent>> InotifyWatcher::read_events() {
    std::vector<WatchEvent> events;
    alignas(inotify_event) char buffer[64 * 1024];
    for (;;) {
        const ssize_t length = ::read(m_fd, buffer, sizeof buffer);
        if (length < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK) {
                break;
            }
            if (errno == EINTR) {
                continue;
            }
            return errno_error("reading inotify events");
        }
        // The kernel writes whole events, each followed by its (NUL-padded) name.
        for (ssize_t offset = 0; offset < length;) {
            inotify_event event;
            std::memcpy(&event, buffer + offset, sizeof event);
            const char* name = event.len > 0 ? buffer + offset + sizeof event : nullptr;
            handle(event.wd, event.mask, name, events);
            offset += static_cast<ssize_t>(sizeof event + event.len);
        }
    }
    return events;
}

}  // namespace pmc::daemon

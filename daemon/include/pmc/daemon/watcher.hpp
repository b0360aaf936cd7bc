#pragma once
// The watcher: what the daemon needs to know about changes under its watched directories,
// independent of the kernel interface behind it (inotify_watcher.hpp is the Linux backend).
// A watcher only reports; it never touches the files. Events are hints, not truth: the pending
// set (pending.hpp) decides from them and from stat() when a file has settled, and an overflow
// or a new directory is answered by a scan (scanner.hpp), reconciled with the catalog.

#include <filesystem>
#include <vector>

#include "pmc/codec/status.hpp"

namespace pmc::daemon {

enum class WatchEventKind {
    written,          // a file was created or its content changed: it has not settled yet
    closed,           // a file was closed after writing: a settle signal
    moved_in,         // a file was renamed into a watched directory: complete, a settle signal
    removed,          // a file or directory was deleted or moved away
    directory_added,  // a new directory (and its subdirectories) is now watched; files may have
                      // appeared in it before its watch existed, so it must be scanned
    overflow,         // the kernel dropped events: every tree must be rescanned
    root_lost,        // a watched root itself was deleted or moved: no more events from it
};

struct WatchEvent {
    WatchEventKind kind = WatchEventKind::written;
    std::filesystem::path path;  // absolute; empty for overflow
};

class Watcher {
  public:
    virtual ~Watcher() = default;

    // Starts watching `root` and every directory below it (symbolic links are not followed).
    // Directories created or moved in later are added as they appear. io_error when the root
    // cannot be watched; subdirectories that cannot be watched are logged and skipped.
    virtual Status watch_tree(const std::filesystem::path& root) = 0;

    // Stops watching `root` and everything below it.
    virtual void unwatch_tree(const std::filesystem::path& root) = 0;

    // A descriptor that polls readable when read_events() has something to return.
    virtual int descriptor() const = 0;

    // Every event queued so far; never blocks (empty when there is none). io_error when the
    // kernel interface fails.
    virtual Result<std::vector<WatchEvent>> read_events() = 0;
};

}  // namespace pmc::daemon

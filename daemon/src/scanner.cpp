#include "pmc/daemon/scanner.hpp"

#include <spdlog/spdlog.h>

#include "pmc/io/file.hpp"
#include "pmc/io/printable.hpp"

#include <algorithm>
#include <cctype>
#include <string>
#include <utility>

namespace pmc::daemon {
namespace fs = std::filesystem;

namespace {

Settled settled_by_mtime(const FileState& state, std::chrono::milliseconds settle) {
    const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::system_clock::now().time_since_epoch());
    const auto age = now - std::chrono::nanoseconds(state.mtime_ns);
    return age >= settle ? Settled::yes : Settled::no;
}

}  // namespace

bool is_mesh_path(const fs::path& path) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension == ".off" || extension == ".obj" || extension == ".ply";
}

Scanner::Scanner(IsUnchanged is_unchanged, Queue queue)
    : m_is_unchanged(std::move(is_unchanged)), m_queue(std::move(queue)) {}

void Scanner::add(const fs::path& dir) {
    m_queued.push_back(dir);
}

void Scanner::cancel(const fs::path& dir) {
    const auto below = [&](const fs::path& root) { return io::is_within(root, dir); };
    m_queued.erase(std::remove_if(m_queued.begin(), m_queued.end(), below), m_queued.end());
    if (m_current && below(m_current->root)) {
        m_current.reset();
    }
}

bool Scanner::start_next() {
    while (!m_current && !m_queued.empty()) {
        fs::path root = std::move(m_queued.front());
        m_queued.pop_front();
        std::error_code ec;
        fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied,
                                            ec);
        if (ec) {
            // A directory that vanished before its scan is no news; anything else is.
            if (ec != std::errc::no_such_file_or_directory) {
                spdlog::warn("cannot scan {}: {}", io::printable(root.native()), ec.message());
                ++m_counts.unreadable;
            }
            continue;
        }
        m_current.emplace(Walk{std::move(root), std::move(it), {}});
    }
    return m_current.has_value();
}

void Scanner::visit(const fs::directory_entry& entry, Walk& walk) {
    std::error_code ec;
    // Symbolic links are not followed: a link could lead out of the watched tree.
    if (entry.symlink_status(ec).type() != fs::file_type::regular || !is_mesh_path(entry.path())) {
        return;
    }
    ++walk.counts.mesh_files;
    const std::optional<FileState> state = probe_file(entry.path());
    if (!state) {
        return;
    }
    if (m_is_unchanged(entry.path())) {
        ++walk.counts.unchanged;
        return;
    }
    ++walk.counts.queued;
    m_queue(entry.path(), settled_by_mtime(*state, m_settle));
}

void Scanner::finish(Walk& walk) {
    spdlog::info("scanned {}: {} mesh files, {} unchanged, {} queued",
                 io::printable(walk.root.native()), walk.counts.mesh_files, walk.counts.unchanged,
                 walk.counts.queued);
    m_counts.mesh_files += walk.counts.mesh_files;
    m_counts.unchanged += walk.counts.unchanged;
    m_counts.queued += walk.counts.queued;
    m_counts.unreadable += walk.counts.unreadable;
}

bool Scanner::step(std::size_t budget) {
    while (budget > 0 && start_next()) {
        Walk& walk = *m_current;
        std::error_code ec;
        for (; budget > 0 && walk.it != fs::recursive_directory_iterator(); --budget) {
            visit(*walk.it, walk);
            walk.it.increment(ec);
            if (ec) {
                spdlog::warn("scan of {} stopped early: {}", io::printable(walk.root.native()),
                             ec.message());
                ++walk.counts.unreadable;
                walk.it = fs::recursive_directory_iterator();
            }
        }
        if (walk.it == fs::recursive_directory_iterator()) {
            finish(walk);
            m_current.reset();
        }
    }
    return !idle();
}

}  // namespace pmc::daemon

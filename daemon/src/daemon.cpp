#include "pmc/daemon/daemon.hpp"

#include "pmc/codec/codec.hpp"
#include "pmc/daemon/inotify_watcher.hpp"
#include "pmc/daemon/lost_roots.hpp"
#include "pmc/daemon/notify.hpp"
#include "pmc/daemon/pending.hpp"
#include "pmc/daemon/scanner.hpp"
#include "pmc/daemon/signals.hpp"
#include "pmc/io/file.hpp"
#include "pmc/io/printable.hpp"
#include "pmc/parallel/tbb_concurrency.hpp"
#include "pmc/storage/archiver.hpp"
#include "pmc/storage/claims.hpp"
#include "pmc/storage/paths.hpp"
#include "pmc/storage/stream_store.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace pmc::daemon {
namespace fs = std::filesystem;

namespace {

// Directory entries a scan visits between two looks at signals and events.
constexpr std::size_t k_scan_step = 64;

// A file another worker holds is looked at again when its claim would run out, or after this
// if sooner: the holder usually finishes long before its lease does.
constexpr std::chrono::milliseconds k_claim_recheck{2'000};
// Past a lease's end before claiming again, so two clocks a little apart still agree it ended.
constexpr std::chrono::milliseconds k_claim_margin{100};

// Every name and path in the log goes through here: a newline in a file name must not forge a
// log line.
std::string shown(const fs::path& path) {
    return io::printable(path.native());
}

std::string shown(const std::string& text) {
    return io::printable(text);
}

std::string shown(const char* text) {
    return io::printable(text);
}

std::string human_bytes(std::uint64_t bytes) {
    constexpr const char* k_units[] = {"B", "kB", "MB", "GB", "TB"};
    double value = static_cast<double>(bytes);
    std::size_t unit = 0;
    while (value >= 1000 && unit + 1 < std::size(k_units)) {
        value /= 1000;
        ++unit;
    }
    return unit == 0 ? std::to_string(bytes) + " B"
                     : fmt::format("{:.1f} {}", value, k_units[unit]);
}

void log_outcome(const storage::ArchiveOutcome& outcome) {
    if (outcome.status != storage::EntryStatus::archived) {
        spdlog::warn("failed {}: {}{}", shown(outcome.name),
                     shown(outcome.error ? outcome.error->message : std::string()),
                     outcome.kept_previous_stream ? " (the previous stream is kept)" : "");
        return;
    }
    const double ratio = outcome.stream_bytes == 0 ? 0.0
                                                   : static_cast<double>(outcome.source_bytes) /
                                                         static_cast<double>(outcome.stream_bytes);
    std::string draco = "no Draco baseline";
    if (outcome.draco_bytes) {
        draco = fmt::format("Draco {}", human_bytes(*outcome.draco_bytes));
    }
    const std::string line =
        fmt::format("archived {}: {} -> {} ({:.1f}:1 to the source), {}, {:.2f} s",
                    shown(outcome.name), human_bytes(outcome.source_bytes),
                    human_bytes(outcome.stream_bytes), ratio, draco, outcome.seconds);
    if (outcome.not_kept.empty()) {
        spdlog::info("{}", line);
        return;
    }
    // A warning: the source holds what the archive does not, so it is not safe to delete.
    spdlog::warn("{}; not kept: {}", line, shown(io::not_kept_text(outcome.not_kept)));
}

// An eventfd the writer thread bumps when an in-flight slot frees up.
class WakeFd {
  public:
    WakeFd() : m_fd(eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
        if (m_fd < 0) {
            throw StartupError(std::string("eventfd: ") + std::strerror(errno));
        }
    }
    ~WakeFd() { ::close(m_fd); }
    WakeFd(const WakeFd&) = delete;
    WakeFd& operator=(const WakeFd&) = delete;

    int descriptor() const { return m_fd; }
    void wake() const {
        const std::uint64_t one = 1;
        [[maybe_unused]] const ssize_t written = ::write(m_fd, &one, sizeof one);
    }
    void drain() const {
        std::uint64_t count = 0;
        [[maybe_unused]] const ssize_t read = ::read(m_fd, &count, sizeof count);
    }

  private:
    int m_fd;
};

std::unique_ptr<storage::Archive> open_archive_or_throw(const Config& config,
                                                        storage::ArchiveAccess access) {
    auto archive = storage::open_archive({config.db_path, config.store_dir}, access);
    if (!archive) {
        throw StartupError("cannot open the archive (catalog " +
                           storage::CatalogLocation(config.db_path).display() +
                           "): " + archive.error().message);
    }
    return std::make_unique<storage::Archive>(std::move(*archive));
}

}  // namespace

struct Daemon::Impl {
    Impl(Config config_, Settings flags_);

    RunResult run();
    void start_watching();
    void cleanup_store();
    std::unique_ptr<Scheduler> make_scheduler();

    std::optional<int> poll_timeout_ms() const;
    void wait_and_handle();
    void handle_signals();
    void handle_watch_events();
    void lose_root(const fs::path& root);
    void rewatch_returned_roots();
    void handle_completions();
    void dispatch_settled();
    void submit(const fs::path& source);
    void warn_on_name_clash(const std::string& name, const fs::path& source);
    void reload();
    void apply_watch_dirs(const std::vector<fs::path>& wanted);
    void maybe_rebuild_scheduler();
    bool batch_done() const;
    std::optional<fs::path> root_of(const fs::path& path) const;
    bool is_unchanged(const fs::path& source);
    bool claim(const fs::path& source);
    void release_claim(const fs::path& source);
    void renew_claims_when_due();

    // Writer thread.
    void commit(storage::PreparedArchive&& prepared);

    Config config;
    Settings flags;
    std::unique_ptr<storage::Archive> writer_archive;  // used by the writer thread only
    std::unique_ptr<storage::Archiver> writer;
    std::unique_ptr<storage::Archive> reader_archive;  // the main thread's connection
    std::unique_ptr<storage::Archiver> checker;
    // The main thread's claims on the files it archives (storage/claims.hpp), on a connection
    // of its own: several workers may share the catalog.
    std::unique_ptr<storage::Archive> claims_archive;
    std::unique_ptr<storage::Claims> claims;
    std::chrono::steady_clock::time_point next_renewal;
    SignalReader signals;
    WakeFd wake;
    std::unique_ptr<Watcher> watcher;  // none with --once
    LostRoots lost_roots;              // watched roots deleted or moved away, until they return
    PendingSet pending;
    Scanner scanner;
    std::unique_ptr<Scheduler> scheduler;
    std::set<fs::path> in_flight;          // sources submitted and not yet committed
    std::set<fs::path> changed_in_flight;  // of those, the ones that settled again meanwhile
    std::map<std::string, fs::path> name_sources;  // catalog name -> last source submitted
    std::optional<int> threads_wanted;             // a reload asked for another thread count
    bool stop_requested = false;

    std::mutex completed_mutex;  // writer -> main: sources whose commit is done
    std::vector<fs::path> completed;
    std::atomic<std::size_t> archived{0}, failed{0}, commit_errors{0};
    std::size_t skipped = 0;         // main thread: files whose path gives no valid catalog name
    std::size_t left_to_others = 0;  // main thread: files another worker had archived meanwhile
};

namespace {

SignalReader open_signals() {
    auto reader = SignalReader::open();
    if (!reader) {
        throw StartupError(reader.error().message);
    }
    return std::move(*reader);
}

}  // namespace

Daemon::Impl::Impl(Config config_, Settings flags_)
    : config(std::move(config_)),
      flags(std::move(flags_)),
      signals(open_signals()),
      pending(config.settle),
      scanner(
          [this](const fs::path& path) { return is_unchanged(path); },
          [this](const fs::path& path, Settled settled) { pending.note_found(path, settled); }) {
    scanner.set_settle(config.settle);
    writer_archive = open_archive_or_throw(config, storage::ArchiveAccess::write);
    writer = std::make_unique<storage::Archiver>(writer_archive->catalog, writer_archive->store);
    reader_archive = open_archive_or_throw(config, storage::ArchiveAccess::read);
    checker = std::make_unique<storage::Archiver>(reader_archive->catalog, reader_archive->store);
    claims_archive = open_archive_or_throw(config, storage::ArchiveAccess::write);
    claims = std::make_unique<storage::Claims>(claims_archive->catalog, storage::make_worker_id());
    spdlog::info("catalog {}, stream store {}, worker {}",
                 shown(writer_archive->catalog.location().display()),
                 shown(writer_archive->store.directory()), shown(claims->worker()));
    cleanup_store();
    if (config.mode == RunMode::watch) {
        start_watching();
    }
    for (const fs::path& root : config.watch_dirs) {
        scanner.add(root);
    }
    scheduler = make_scheduler();
}

// After a crash, the store may hold a stream whose catalog row was never committed, or the
// temporary file of an interrupted write: neither is referenced, both go.
void Daemon::Impl::cleanup_store() {
    auto report = writer->remove_unreferenced_streams();
    if (!report) {
        throw StartupError("cannot clean up the stream store: " + report.error().message);
    }
    if (!report->removed_streams.empty() || !report->removed_temporaries.empty()) {
        spdlog::info("removed {} unreferenced streams and {} temporary files ({})",
                     report->removed_streams.size(), report->removed_temporaries.size(),
                     human_bytes(report->bytes_freed));
    }
}

void Daemon::Impl::start_watching() {
    auto created = InotifyWatcher::create();
    if (!created) {
        throw StartupError(created.error().message);
    }
    watcher = std::move(*created);
    for (const fs::path& root : config.watch_dirs) {
        if (Status watched = watcher->watch_tree(root); !watched) {
            throw StartupError(watched.error().message);
        }
    }
}

std::unique_ptr<Scheduler> Daemon::Impl::make_scheduler() {
    SchedulerHooks hooks;
    hooks.prepare = storage::prepare_archive;
    hooks.commit = [this](storage::PreparedArchive&& prepared) { commit(std::move(prepared)); };
    hooks.slot_freed = [this] { wake.wake(); };
    return std::make_unique<Scheduler>(SchedulerOptions{config.threads, config.max_in_flight()},
                                       std::move(hooks));
}

void Daemon::Impl::commit(storage::PreparedArchive&& prepared) {
    auto outcome = writer->commit(prepared);
    if (!outcome) {
        // A full disk says so (ErrorCode::no_space); the catalog and the store are unchanged.
        spdlog::error("cannot store {}: {}", shown(prepared.request.name),
                      shown(outcome.error().message));
        ++commit_errors;
    } else {
        log_outcome(*outcome);
        ++(outcome->status == storage::EntryStatus::archived ? archived : failed);
    }
    std::lock_guard lock(completed_mutex);
    completed.push_back(prepared.request.source);
}

std::optional<fs::path> Daemon::Impl::root_of(const fs::path& path) const {
    for (const fs::path& root : config.watch_dirs) {
        if (io::is_within(path, root)) {
            return root;
        }
    }
    return std::nullopt;
}

bool Daemon::Impl::is_unchanged(const fs::path& source) {
    const std::optional<fs::path> root = root_of(source);
    if (!root) {
        return true;  // outside every watched tree now (a reload removed it): nothing to do
    }
    const Result<std::string> name = storage::archive_name(source, *root);
    if (!name) {
        return false;  // submit() says why it is skipped
    }
    io::OpenOptions open;
    open.beneath = *root;
    auto unchanged = checker->is_unchanged(source, *name, open);
    if (!unchanged) {
        spdlog::warn("cannot compare {} with the catalog: {}", shown(source),
                     shown(unchanged.error().message));
        return false;  // archive it: at worst redone work
    }
    return *unchanged;
}

// Whether this worker archives `source` now: it holds the claim, and the file still needs
// archiving (another worker may have committed it between is_unchanged() and the claim; it
// releases its claim only after its commit). A file another worker holds goes back to the
// pending set until that claim may have run out.
bool Daemon::Impl::claim(const fs::path& source) {
    const std::int64_t now = storage::unix_now_ms();
    auto outcome = claims->claim(source.string(), now, config.claim_lease.count());
    if (!outcome) {
        spdlog::warn("cannot claim {} in the catalog ({}); archiving it anyway", shown(source),
                     shown(outcome.error().message));
        return true;  // at worst two workers do the same work and commit the same stream
    }
    if (!outcome->claimed) {
        const std::chrono::milliseconds left(
            std::max<std::int64_t>(outcome->expires_at_ms - now, 0));
        spdlog::debug("{} is being archived by {}", shown(source), shown(outcome->holder));
        pending.note_deferred(source, std::min(left + k_claim_margin, k_claim_recheck));
        return false;
    }
    if (is_unchanged(source)) {
        ++left_to_others;
        release_claim(source);
        return false;
    }
    return true;
}

void Daemon::Impl::release_claim(const fs::path& source) {
    if (Status released = claims->release(source.string()); !released) {
        // It runs out by itself; until then other workers leave the file alone.
        spdlog::warn("cannot release the claim on {}: {}", shown(source),
                     shown(released.error().message));
    }
}

// While anything is in flight, every claim this worker holds is renewed each third of the lease.
void Daemon::Impl::renew_claims_when_due() {
    const auto now = std::chrono::steady_clock::now();
    if (in_flight.empty() || now < next_renewal) {
        return;
    }
    next_renewal = now + config.claim_lease / 3;
    auto renewed = claims->renew_all(storage::unix_now_ms(), config.claim_lease.count());
    if (!renewed) {
        spdlog::warn("cannot renew this worker's claims: {}", shown(renewed.error().message));
    } else if (*renewed < in_flight.size()) {
        // Another worker took a claim over (this one was stalled past its lease): both archive
        // the file, and both commit the same stream.
        spdlog::warn("{} of this worker's {} claims had been taken over",
                     in_flight.size() - *renewed, in_flight.size());
    }
}

// lion.obj and lion.off in one directory (or one relative path under two roots) share a
// name; each archive replaces the other's entry. Said once per pair.
void Daemon::Impl::warn_on_name_clash(const std::string& name, const fs::path& source) {
    const auto [it, inserted] = name_sources.try_emplace(name, source);
    if (!inserted && it->second != source) {
        spdlog::warn("{} and {} both have the name {}: the one archived last wins",
                     shown(it->second), shown(source), shown(name));
        it->second = source;
    }
}

void Daemon::Impl::submit(const fs::path& source) {
    if (in_flight.count(source) > 0) {
        changed_in_flight.insert(source);  // settled again while being archived: redo it after
        return;
    }
    const std::optional<fs::path> root = root_of(source);
    if (!root) {
        return;
    }
    const Result<std::string> name = storage::archive_name(source, *root);
    if (!name) {
        // No name to record a failure under: said here, once each time the file settles.
        spdlog::warn("skipped {}", shown(name.error().message));  // the message names the file
        ++skipped;
        return;
    }
    if (is_unchanged(source) || !claim(source)) {
        return;
    }
    storage::ArchiveRequest request;
    request.source = source;
    request.name = *name;
    warn_on_name_clash(request.name, source);
    request.options.bits = config.bits;
    request.options.exact_positions = config.exact_positions;
    request.options.attribute_bits = config.attribute_bits;
    request.options.normal_bits = config.normal_bits;
    request.options.exact_attributes = config.exact_attributes;
    request.options.concurrency = &parallel::tbb_concurrency();  // the scheduler isolates it
    request.draco_baseline = config.draco_baseline == DracoBaseline::yes;
    // Opened beneath its root: no link on the way is followed, even one renamed in meanwhile.
    request.open.beneath = *root;
    request.max_file_bytes = config.max_file_bytes;
    if (in_flight.empty()) {
        next_renewal = std::chrono::steady_clock::now() + config.claim_lease / 3;
    }
    in_flight.insert(source);
    scheduler->submit(std::move(request));
}

void Daemon::Impl::dispatch_settled() {
    if (threads_wanted) {
        return;  // draining for a new scheduler
    }
    while (scheduler->has_capacity() && !pending.empty()) {
        const std::size_t room = scheduler->options().max_in_flight - scheduler->in_flight();
        const std::vector<fs::path> settled = pending.take_settled(room);
        if (settled.empty()) {
            return;
        }
        for (const fs::path& source : settled) {
            if (scheduler->has_capacity()) {
                submit(source);
            } else {
                pending.note_closed(source);  // taken but no room left: first in line again
            }
        }
    }
}

void Daemon::Impl::handle_completions() {
    wake.drain();
    std::vector<fs::path> done;
    {
        std::lock_guard lock(completed_mutex);
        done.swap(completed);
    }
    for (const fs::path& source : done) {
        release_claim(source);
        in_flight.erase(source);
        if (changed_in_flight.erase(source) > 0) {
            pending.note_closed(source);  // it settled meanwhile: take it at once
        }
    }
    if (!done.empty() && in_flight.empty()) {
        // No encode is running: give back the arrays the codec keeps for the next one, so an
        // idle daemon does not hold hundreds of megabytes it is not using.
        codec::release_cached_memory();
    }
}

void Daemon::Impl::handle_watch_events() {
    auto events = watcher->read_events();
    if (!events) {
        spdlog::error("{}; rescanning", shown(events.error().message));
        for (const fs::path& root : config.watch_dirs) {
            scanner.add(root);
        }
        return;
    }
    for (const WatchEvent& event : *events) {
        switch (event.kind) {
            case WatchEventKind::written:
                if (is_mesh_path(event.path)) {
                    pending.note_written(event.path);
                }
                break;
            case WatchEventKind::closed:
            case WatchEventKind::moved_in:
                if (is_mesh_path(event.path)) {
                    pending.note_closed(event.path);
                }
                break;
            case WatchEventKind::removed:
                pending.forget(event.path);
                scanner.cancel(event.path);
                break;
            case WatchEventKind::directory_added:
                scanner.add(event.path);
                break;
            case WatchEventKind::overflow:
                spdlog::warn("the kernel's event queue overflowed; rescanning every watched tree");
                for (const fs::path& root : config.watch_dirs) {
                    scanner.add(root);
                }
                break;
            case WatchEventKind::root_lost:
                lose_root(event.path);
                break;
        }
    }
}

// A watched root deleted or moved away: what was pending below it is forgotten, and the root is
// looked for until it is back (rewatch_returned_roots).
void Daemon::Impl::lose_root(const fs::path& root) {
    spdlog::warn("watched directory {} was removed or moved; watching for it to come back",
                 shown(root));
    pending.forget(root);
    scanner.cancel(root);
    lost_roots.add(root);
}

void Daemon::Impl::rewatch_returned_roots() {
    for (const fs::path& root : lost_roots.take_returned()) {
        if (Status watched = watcher->watch_tree(root); !watched) {
            spdlog::error("watched directory {} is back but cannot be watched: {}", shown(root),
                          shown(watched.error().message));
            lost_roots.add(root);  // tried again at the next look
            continue;
        }
        spdlog::info("watched directory {} is back: watching and scanning it again", shown(root));
        scanner.add(root);
    }
}

void Daemon::Impl::handle_signals() {
    for (const int signal : signals.read_signals()) {
        if (signal == SIGHUP) {
            reload();
        } else {
            spdlog::info("{} received: stopping", signal == SIGINT ? "SIGINT" : "SIGTERM");
            stop_requested = true;
        }
    }
}

std::optional<int> Daemon::Impl::poll_timeout_ms() const {
    if (!scanner.idle() || (threads_wanted && scheduler->in_flight() == 0)) {
        return 0;
    }
    // The claims of the files in flight are renewed in time, whatever else wakes us.
    std::optional<PendingSet::Clock::duration> renewal;
    if (!in_flight.empty()) {
        renewal = std::max(PendingSet::Clock::duration::zero(),
                           next_renewal - std::chrono::steady_clock::now());
    }
    std::optional<PendingSet::Clock::duration> next = renewal;
    if (!threads_wanted && scheduler->has_capacity()) {  // otherwise a freed slot wakes us
        if (const auto check = pending.time_to_next_check()) {
            next = next ? std::min(*next, *check) : *check;
        }
    }
    if (const auto look = lost_roots.time_to_next_check()) {
        next = next ? std::min(*next, *look) : *look;
    }
    if (!next) {
        return std::nullopt;
    }
    // Round up: waking a millisecond early would find nothing settled and spin.
    const auto ms = std::chrono::ceil<std::chrono::milliseconds>(*next).count();
    return static_cast<int>(std::min<long long>(ms, 60'000));
}

void Daemon::Impl::wait_and_handle() {
    std::vector<pollfd> fds{{signals.descriptor(), POLLIN, 0}, {wake.descriptor(), POLLIN, 0}};
    if (watcher) {
        fds.push_back({watcher->descriptor(), POLLIN, 0});
    }
    const std::optional<int> timeout = poll_timeout_ms();
    if (::poll(fds.data(), fds.size(), timeout.value_or(-1)) < 0 && errno != EINTR) {
        throw StartupError(std::string("poll: ") + std::strerror(errno));
    }
    if (fds[0].revents & POLLIN) {
        handle_signals();
    }
    if (fds[1].revents & POLLIN) {
        handle_completions();
    }
    if (watcher && (fds[2].revents & POLLIN)) {
        handle_watch_events();
    }
}

bool Daemon::Impl::batch_done() const {
    return scanner.idle() && pending.empty() && scheduler->in_flight() == 0;
}

RunResult Daemon::Impl::run() {
    notify_service_manager("READY=1\nSTATUS=watching");
    spdlog::info("pmcd {}: {} watched director{}, {} thread{}, {} bits, settle {} ms",
                 config.mode == RunMode::once ? "--once" : "started", config.watch_dirs.size(),
                 config.watch_dirs.size() == 1 ? "y" : "ies", config.threads,
                 config.threads == 1 ? "" : "s", config.bits, config.settle.count());
    while (!stop_requested) {
        if (config.mode == RunMode::once && batch_done()) {
            break;
        }
        wait_and_handle();
        if (stop_requested) {
            break;
        }
        if (watcher) {
            rewatch_returned_roots();
        }
        renew_claims_when_due();
        scanner.step(k_scan_step);
        maybe_rebuild_scheduler();
        dispatch_settled();
    }
    notify_service_manager("STOPPING=1");
    const bool finished = batch_done();
    const Drained drained = scheduler->stop(k_shutdown_grace);
    if (drained == Drained::no) {
        spdlog::warn("abandoned the encodes still running; they will be redone at next start");
    }
    // What this worker leaves unfinished is free for the others at once, not after the lease.
    if (Status released = claims->release_all(); !released) {
        spdlog::warn("cannot release this worker's claims: {}", shown(released.error().message));
    }
    spdlog::info(
        "{}: {} archived, {} failed{}{}{}", stop_requested ? "stopped" : "done", archived.load(),
        failed.load(), skipped > 0 ? fmt::format(", {} skipped", skipped) : "",
        left_to_others > 0 ? fmt::format(", {} archived by other workers", left_to_others) : "",
        commit_errors > 0 ? fmt::format(", {} not stored", commit_errors.load()) : "");

    RunResult result{0, drained};
    if (config.mode == RunMode::once) {
        if (commit_errors > 0 || !finished) {
            result.exit_code = 1;
        } else if (failed > 0 || skipped > 0) {
            result.exit_code = 2;
        }
    }
    return result;
}

void Daemon::Impl::reload() {
    notify_service_manager("RELOADING=1");
    if (config.config_file.empty()) {
        spdlog::info("SIGHUP: no config file was given, nothing to reload");
        notify_service_manager("READY=1");
        return;
    }
    Config next;
    try {
        next = load_config(flags, config.mode, config.config_file);
    } catch (const ConfigError& e) {
        spdlog::error("SIGHUP: keeping the current configuration: {}", shown(e.what()));
        notify_service_manager("READY=1");
        return;
    }
    spdlog::set_level(spdlog::level::from_str(next.log_level));
    if (next.db_path != config.db_path || next.store_dir != config.store_dir) {
        spdlog::warn("SIGHUP: a new catalog or store path takes effect only at restart");
    }
    apply_watch_dirs(next.watch_dirs);
    config.bits = next.bits;
    config.draco_baseline = next.draco_baseline;
    config.exact_positions = next.exact_positions;
    config.attribute_bits = next.attribute_bits;
    config.normal_bits = next.normal_bits;
    config.exact_attributes = next.exact_attributes;
    config.settle = next.settle;
    config.claim_lease = next.claim_lease;
    config.max_file_bytes = next.max_file_bytes;
    config.log_level = next.log_level;
    pending.set_settle(next.settle);
    scanner.set_settle(next.settle);
    if (next.threads != scheduler->options().threads) {
        threads_wanted = next.threads;  // applied once the current work has drained
    }
    spdlog::info("SIGHUP: configuration reloaded from {}", shown(config.config_file));
    notify_service_manager("READY=1");
}

void Daemon::Impl::apply_watch_dirs(const std::vector<fs::path>& wanted) {
    for (const fs::path& root : config.watch_dirs) {
        if (std::find(wanted.begin(), wanted.end(), root) == wanted.end()) {
            spdlog::info("no longer watching {}", shown(root));
            if (watcher) {
                watcher->unwatch_tree(root);
            }
            scanner.cancel(root);
            pending.forget(root);
            lost_roots.forget(root);
        }
    }
    std::vector<fs::path> kept;
    for (const fs::path& root : wanted) {
        const bool known = std::find(config.watch_dirs.begin(), config.watch_dirs.end(), root) !=
                           config.watch_dirs.end();
        if (!known && watcher) {
            if (Status watched = watcher->watch_tree(root); !watched) {
                spdlog::error("SIGHUP: {}", shown(watched.error().message));
                continue;
            }
        }
        if (!known) {
            spdlog::info("now watching {}", shown(root));
            scanner.add(root);
        }
        kept.push_back(root);
    }
    config.watch_dirs = std::move(kept);
}

// A oneTBB arena's size is fixed, so a new thread count means a new scheduler: built once the
// old one has committed everything in flight (dispatch pauses meanwhile).
void Daemon::Impl::maybe_rebuild_scheduler() {
    if (!threads_wanted || scheduler->in_flight() > 0) {
        return;
    }
    scheduler->stop(std::chrono::milliseconds::max());
    scheduler.reset();
    config.threads = *threads_wanted;
    threads_wanted.reset();
    scheduler = make_scheduler();
    spdlog::info("now using {} thread{}", config.threads, config.threads == 1 ? "" : "s");
}

Daemon::Daemon(Config config, Settings flags)
    : m_impl(std::make_unique<Impl>(std::move(config), std::move(flags))) {}

Daemon::~Daemon() = default;

RunResult Daemon::run() {
    return m_impl->run();
}

}  // namespace pmc::daemon

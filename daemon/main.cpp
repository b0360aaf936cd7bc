// pmcd: watches directories and archives every polygon mesh dropped into them.
// Exit status: 0 done (or stopped cleanly), 2 (--once) some meshes recorded as failed or skipped,
// 1 the daemon could not work (bad flags or configuration, archive not writable, ...).

#include "pmc/daemon/config.hpp"
#include "pmc/daemon/daemon.hpp"
#include "pmc/daemon/signals.hpp"
#include "pmc/io/byte_size.hpp"
#include "pmc/io/printable.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

namespace {

struct Flags {
    pmc::daemon::Settings settings;
    std::vector<std::string> watch;  // paths as strings: CLI11 would take a path for a container
    std::string db, store, config_file, max_file_bytes;
    bool once = false;

    // The parsed strings into settings; an empty string is "not given". Throws ConfigError.
    void finish() {
        settings.watch_dirs.assign(watch.begin(), watch.end());
        if (!db.empty()) {
            settings.db_path = db;
        }
        if (!store.empty()) {
            settings.store_dir = store;
        }
        if (!max_file_bytes.empty()) {
            const pmc::Result<std::uint64_t> bytes = pmc::io::parse_byte_size(max_file_bytes);
            if (!bytes.ok())
                throw pmc::daemon::ConfigError("--max-file-bytes: " + bytes.error().message);
            settings.max_file_bytes = *bytes;
        }
    }
};

void define_flags(CLI::App& app, Flags& flags) {
    auto& s = flags.settings;
    app.add_option("--watch", flags.watch, "Directory to watch (repeatable)");
    app.add_option("--db", flags.db, "Catalog: a SQLite file or a postgresql:// URI");
    app.add_option("--store", flags.store, "Stream store directory");
    app.add_option("--threads", s.threads, "Meshes encoded at once");
    app.add_option("--bits", s.bits, "Quantization bits per axis");
    app.add_option("--attribute-bits", s.attribute_bits,
                   "Grid bits of float texture coordinates, colours and properties");
    app.add_option("--normal-bits", s.normal_bits, "Bits per octahedral axis of unit normals");
    app.add_option("--settle-ms", s.settle_ms, "Quiet time before a file is taken");
    app.add_option("--claim-lease-ms", s.claim_lease_ms,
                   "How long a file this worker archives stays claimed unless renewed");
    app.add_option("--max-file-bytes", flags.max_file_bytes,
                   "Refuse, unread, mesh files larger than this (default 2Gi)");
    app.add_option("--log-level", s.log_level, "trace, debug, info, warn, error");
    app.add_option("--config", flags.config_file, "Config file (key = value lines)");
    app.add_flag("--once", flags.once, "Scan, archive everything pending, exit");
    app.add_flag_callback(
        "--no-draco-baseline", [&s] { s.draco_baseline = false; },
        "Do not measure Draco's size for each mesh");
    app.add_flag_callback(
        "--exact-positions", [&s] { s.exact_positions = true; },
        "Keep every coordinate bit for bit (default: quantized to --bits)");
    app.add_flag_callback(
        "--exact-attributes", [&s] { s.exact_attributes = true; },
        "Keep float attributes bit for bit (default: on grids of --attribute-bits)");
}

void set_up_logging() {
    auto logger = spdlog::stderr_color_mt("pmcd");
    // Under systemd the journal stamps each line itself.
    logger->set_pattern(std::getenv("JOURNAL_STREAM") ? "[%l] %v" : "%Y-%m-%d %H:%M:%S.%e [%l] %v");
    spdlog::set_default_logger(logger);
}

}  // namespace

int main(int argc, char** argv) {
    // First, before any thread exists, so every thread inherits the mask (see signals.hpp).
    pmc::daemon::block_daemon_signals();
    set_up_logging();

    CLI::App app{"pmcd: watches directories and archives the polygon meshes dropped into them"};
    Flags flags;
    define_flags(app, flags);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 1;
    }
    try {
        flags.finish();
        const auto mode = flags.once ? pmc::daemon::RunMode::once : pmc::daemon::RunMode::watch;
        pmc::daemon::Config config =
            pmc::daemon::load_config(flags.settings, mode, flags.config_file);
        spdlog::set_level(spdlog::level::from_str(config.log_level));
        pmc::daemon::Daemon daemon(std::move(config), flags.settings);
        const pmc::daemon::RunResult result = daemon.run();
        if (result.drained == pmc::daemon::Drained::no) {
            spdlog::shutdown();
            std::_Exit(result.exit_code);  // see RunResult: abandoned encodes wrote nothing
        }
        return result.exit_code;
    } catch (const pmc::daemon::ConfigError& e) {
        spdlog::error("configuration: {}", pmc::io::printable(e.what()));
    } catch (const pmc::daemon::StartupError& e) {
        spdlog::error("{}", pmc::io::printable(e.what()));
    } catch (const std::exception& e) {
        spdlog::critical("{}", pmc::io::printable(e.what()));
    }
    return 1;
}

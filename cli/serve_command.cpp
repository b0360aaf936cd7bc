// pmc serve: the read-only HTTP server over the catalog and the stream store, with the browser
// viewer. Flags and start-up here; what is served is cli/serve/router.hpp, how is
// cli/serve/http_server.hpp.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "archive_location.hpp"
#include "commands.hpp"
#include "pmc/storage/paths.hpp"
#include "serve/http_server.hpp"
#include "serve/router.hpp"
#include "serve/static_files.hpp"

namespace pmc::cli {

namespace {

namespace fs = std::filesystem;

struct ServeArgs {
    LocationArgs location;
    std::string listen = "127.0.0.1:8080";
    std::string viewer;
    unsigned threads = 2;
    std::size_t max_connections = serve::ServerLimits{}.max_connections;
    std::string log_level = "info";
};

// "HOST:PORT", "[V6]:PORT" or ":PORT" (loopback) into the options' address and port.
void parse_listen(const std::string& text, serve::ServerOptions& options) {
    const std::size_t colon = text.rfind(':');
    if (colon == std::string::npos) {
        throw CommandError("--listen " + text + ": expected HOST:PORT", k_exit_usage);
    }
    std::string host = text.substr(0, colon);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
        host = host.substr(1, host.size() - 2);
    }
    options.address = host.empty() ? "127.0.0.1" : host;
    const std::string port = text.substr(colon + 1);
    char* end = nullptr;
    const unsigned long value = std::strtoul(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || value > 65535) {
        throw CommandError("--listen " + text + ": the port must be 0..65535", k_exit_usage);
    }
    options.port = static_cast<std::uint16_t>(value);
}

// The viewer beside the executable: BUILD/viewer for BUILD/cli/pmc, PREFIX/share/pmc/viewer
// for PREFIX/bin/pmc. nullopt when neither exists.
std::optional<fs::path> default_viewer_dir() {
    std::error_code error;
    const fs::path exe = fs::read_symlink("/proc/self/exe", error);
    if (error) {
        return std::nullopt;
    }
    for (const fs::path& candidate :
         {exe.parent_path().parent_path() / "viewer",
          exe.parent_path().parent_path() / "share" / "pmc" / "viewer"}) {
        if (fs::is_regular_file(candidate / "index.html", error)) {
            return candidate;
        }
    }
    return std::nullopt;
}

serve::StaticFiles load_viewer(const std::string& flag) {
    const std::optional<fs::path> dir = flag.empty() ? default_viewer_dir() : fs::path(flag);
    if (!dir) {
        spdlog::warn(
            "no viewer files found beside the executable: serving the API only "
            "(give --viewer DIR)");
        return {};
    }
    auto files = serve::StaticFiles::load(*dir);
    if (!files.ok()) {
        throw CommandError(files.error());
    }
    if (files->respond("", {}) == std::nullopt) {
        throw CommandError(dir->string() + ": no index.html in the viewer folder", k_exit_failure);
    }
    spdlog::info("viewer: {} files from {}", files->size(), dir->string());
    return std::move(*files);
}

void set_up_logging(const std::string& level) {
    auto logger = spdlog::stderr_color_mt("pmc-serve");
    // Under systemd the journal stamps each line itself.
    logger->set_pattern(std::getenv("JOURNAL_STREAM") ? "[%l] %v" : "%Y-%m-%d %H:%M:%S.%e [%l] %v");
    spdlog::set_default_logger(logger);
    const spdlog::level::level_enum parsed = spdlog::level::from_str(level);
    if (parsed == spdlog::level::off && level != "off") {
        throw CommandError("--log-level " + level +
                               ": expected trace, debug, info, warn, "
                               "error or off",
                           k_exit_usage);
    }
    spdlog::set_level(parsed);
}

void run_serve(const ServeArgs& args) {
    serve::ServerOptions options;
    parse_listen(args.listen, options);
    options.threads = std::max(1u, args.threads);
    options.limits.max_connections = std::max<std::size_t>(1, args.max_connections);
    set_up_logging(args.log_level);

    storage::Archive archive = open_archive(args.location, storage::ArchiveAccess::read);
    spdlog::info("catalog {}, stream store {}", archive.catalog.location().display(),
                 archive.store.directory().string());
    auto router = std::make_shared<serve::Router>(
        std::move(archive.catalog), std::move(archive.store), load_viewer(args.viewer));
    auto server = serve::HttpServer::listen(
        options, [router](const serve::HttpRequest& request) { return router->handle(request); });
    if (!server.ok()) {
        throw CommandError(server.error());
    }
    const std::string shown = (*server)->address().find(':') == std::string::npos
                                  ? (*server)->address()
                                  : "[" + (*server)->address() + "]";
    spdlog::info("listening on http://{}:{}/ ({} threads, at most {} connections)", shown,
                 (*server)->port(), options.threads, options.limits.max_connections);
    (*server)->run(serve::StopSignals::handle);
    spdlog::info("stopped");
}

}  // namespace

void register_serve_command(CLI::App& app) {
    auto args = std::make_shared<ServeArgs>();
    CLI::App* command = app.add_subcommand(
        "serve",
        "Serve the catalog, its streams (with byte ranges) and the browser viewer over "
        "HTTP (read-only)");
    add_location_options(command, args->location);
    command->add_option("--listen", args->listen,
                        "Address and port (default 127.0.0.1:8080, loopback; port 0 = any free)");
    command->add_option("--viewer", args->viewer,
                        "Folder of the viewer's files (default: the one beside the executable)");
    command->add_option("--threads", args->threads, "Threads serving requests (default 2)")
        ->check(CLI::Range(1, 64));
    command
        ->add_option("--max-connections", args->max_connections,
                     "Open connections at most; more are answered 503 (default 256)")
        ->check(CLI::Range(1, 100000));
    command->add_option("--log-level", args->log_level,
                        "trace, debug, info (one line per request), warn, error, off");
    command->callback([args] { run_serve(*args); });
}

}  // namespace pmc::cli

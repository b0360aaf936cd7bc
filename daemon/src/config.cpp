#include "pmc/daemon/config.hpp"

#include "pmc/codec/codec.hpp"
#include "pmc/io/byte_size.hpp"
#include "pmc/io/file.hpp"
#include "pmc/storage/paths.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <set>
#include <thread>

namespace pmc::daemon {
namespace fs = std::filesystem;

namespace {

constexpr std::array k_log_levels{"trace", "debug", "info", "warn", "error", "critical", "off"};

std::string_view trim(std::string_view text) {
    const auto is_space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
    while (!text.empty() && is_space(text.front())) {
        text.remove_prefix(1);
    }
    while (!text.empty() && is_space(text.back())) {
        text.remove_suffix(1);
    }
    return text;
}

// "pmcd.conf:7: " so every message points at the line to fix.
struct Where {
    const std::string& origin;
    std::size_t line;
    std::string prefix() const { return origin + ":" + std::to_string(line) + ": "; }
};

long long parse_integer(std::string_view value, std::string_view key, const Where& where) {
    long long result = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), result);
    if (ec != std::errc() || end != value.data() + value.size()) {
        throw ConfigError(where.prefix() + "`" + std::string(key) + "` needs an integer, not `" +
                          std::string(value) + "`");
    }
    return result;
}

bool parse_boolean(std::string_view value, std::string_view key, const Where& where) {
    std::string lower(value);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower == "yes" || lower == "true" || lower == "on" || lower == "1") {
        return true;
    }
    if (lower == "no" || lower == "false" || lower == "off" || lower == "0") {
        return false;
    }
    throw ConfigError(where.prefix() + "`" + std::string(key) + "` needs yes or no, not `" +
                      std::string(value) + "`");
}

template <typename T>
void set_once(std::optional<T>& field, T value, std::string_view key, const Where& where) {
    if (field) {
        throw ConfigError(where.prefix() + "`" + std::string(key) + "` is given twice");
    }
    field = std::move(value);
}

fs::path resolve_path(std::string_view value, const fs::path& base_dir) {
    fs::path path{std::string(value)};
    return path.is_absolute() || base_dir.empty() ? path : base_dir / path;
}

void apply_setting(Settings& settings, std::string_view key, std::string_view value,
                   const Where& where, const fs::path& base_dir) {
    if (key == "watch") {
        settings.watch_dirs.push_back(resolve_path(value, base_dir));
    } else if (key == "db") {
        // A PostgreSQL URI is no path: relative to nothing, kept as written.
        set_once(settings.db_path,
                 storage::is_postgres_uri(value) ? fs::path(std::string(value))
                                                 : resolve_path(value, base_dir),
                 key, where);
    } else if (key == "store") {
        set_once(settings.store_dir, resolve_path(value, base_dir), key, where);
    } else if (key == "threads") {
        set_once(settings.threads, static_cast<int>(parse_integer(value, key, where)), key, where);
    } else if (key == "bits") {
        set_once(settings.bits, static_cast<int>(parse_integer(value, key, where)), key, where);
    } else if (key == "draco_baseline") {
        set_once(settings.draco_baseline, parse_boolean(value, key, where), key, where);
    } else if (key == "exact_positions") {
        set_once(settings.exact_positions, parse_boolean(value, key, where), key, where);
    } else if (key == "attribute_bits") {
        set_once(settings.attribute_bits, static_cast<int>(parse_integer(value, key, where)), key,
                 where);
    } else if (key == "normal_bits") {
        set_once(settings.normal_bits, static_cast<int>(parse_integer(value, key, where)), key,
                 where);
    } else if (key == "exact_attributes") {
        set_once(settings.exact_attributes, parse_boolean(value, key, where), key, where);
    } else if (key == "settle_ms") {
        set_once(settings.settle_ms, parse_integer(value, key, where), key, where);
    } else if (key == "claim_lease_ms") {
        set_once(settings.claim_lease_ms, parse_integer(value, key, where), key, where);
    } else if (key == "max_file_bytes") {
        const Result<std::uint64_t> bytes = io::parse_byte_size(value);
        if (!bytes.ok())
            throw ConfigError(where.prefix() + "`max_file_bytes`: " + bytes.error().message);
        set_once(settings.max_file_bytes, *bytes, key, where);
    } else if (key == "log_level") {
        set_once(settings.log_level, std::string(value), key, where);
    } else {
        throw ConfigError(where.prefix() + "unknown key `" + std::string(key) +
                          "` (known: watch, db, store, threads, bits, draco_baseline, "
                          "exact_positions, attribute_bits, normal_bits, exact_attributes, "
                          "settle_ms, claim_lease_ms, max_file_bytes, log_level)");
    }
}

// The absolute, symlink-free form of a path that may not exist yet (the catalog before its
// first run): the deepest existing ancestor is canonicalized and the rest appended.
fs::path absolute_form(const fs::path& path) {
    std::error_code ec;
    fs::path absolute = fs::absolute(path, ec).lexically_normal();
    fs::path existing = absolute;
    std::vector<fs::path> missing;  // innermost first
    while (!fs::exists(existing, ec) && existing.has_relative_path()) {
        missing.push_back(existing.filename());
        existing = existing.parent_path();
    }
    fs::path result = fs::canonical(existing, ec);
    if (ec) {
        return absolute;
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
        result /= *it;
    }
    return result;
}

std::vector<fs::path> resolve_watch_dirs(const std::vector<fs::path>& requested) {
    if (requested.empty()) {
        throw ConfigError("no directory to watch: give --watch DIR or `watch = DIR` in the config");
    }
    std::vector<fs::path> dirs;
    for (const fs::path& dir : requested) {
        std::error_code ec;
        const fs::path canonical = fs::canonical(dir, ec);
        if (ec || !fs::is_directory(canonical, ec)) {
            throw ConfigError("watch directory " + dir.string() +
                              (ec ? ": " + ec.message() : std::string(": not a directory")));
        }
        if (std::find(dirs.begin(), dirs.end(), canonical) == dirs.end()) {
            dirs.push_back(canonical);
        }
    }
    // Nested roots would give one file two names.
    for (const fs::path& a : dirs) {
        for (const fs::path& b : dirs) {
            if (a != b && io::is_within(a, b)) {
                throw ConfigError("watch directory " + a.string() + " lies inside " + b.string() +
                                  "; watch only the outer one");
            }
        }
    }
    return dirs;
}

void check_outside_watched(const fs::path& path, std::string_view what, const Config& config) {
    for (const fs::path& dir : config.watch_dirs) {
        if (io::is_within(path, dir)) {
            throw ConfigError(std::string(what) + " " + path.string() +
                              " lies inside the watched directory " + dir.string() +
                              "; pmcd never writes under watched directories");
        }
    }
}

void resolve_storage_paths(const Settings& merged, Config& config) {
    const fs::path db_flag = merged.db_path.value_or(fs::path{});
    auto db = storage::resolve_db_path(db_flag);
    if (!db) {
        throw ConfigError("catalog path: " + db.error().message);
    }
    if (db->is_postgres()) {
        config.db_path = db->uri();  // untouched: absolute_form would fold its "//"
    } else {
        config.db_path = absolute_form(db->sqlite_path());
        check_outside_watched(config.db_path, "the catalog", config);
    }

    // Without a flag or $PMC_STORE, the store is the one the catalog recorded (known only once
    // it is open), else the default: left empty here, for storage::open_archive() to decide.
    if (auto store = storage::explicit_store_dir(merged.store_dir.value_or(fs::path{}))) {
        config.store_dir = absolute_form(*store);
        check_outside_watched(config.store_dir, "the stream store", config);
    }
}

int resolve_threads(std::optional<int> requested) {
    if (!requested) {
        return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    }
    if (*requested < 1 || *requested > k_max_threads) {
        throw ConfigError("threads must be in 1.." + std::to_string(k_max_threads) + ", not " +
                          std::to_string(*requested));
    }
    return *requested;
}

template <typename T>
std::optional<T> prefer(const std::optional<T>& flag, const std::optional<T>& file) {
    return flag ? flag : file;
}

// A bits setting in low..high (the codec's range for it), or the default when not given.
int resolve_bits(const char* key, std::optional<int> given, int fallback, int low, int high) {
    const int bits = given.value_or(fallback);
    if (bits < low || bits > high) {
        throw ConfigError(std::string(key) + " must be in " + std::to_string(low) + ".." +
                          std::to_string(high) + ", not " + std::to_string(bits));
    }
    return bits;
}

}  // namespace

Settings parse_config_text(std::string_view text, const std::string& origin,
                           const fs::path& base_dir) {
    Settings settings;
    std::size_t line_number = 0;
    while (!text.empty()) {
        const std::size_t end = std::min(text.find('\n'), text.size());
        std::string_view line = text.substr(0, end);
        text.remove_prefix(std::min(end + 1, text.size()));
        ++line_number;
        const Where where{origin, line_number};

        if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
            line = line.substr(0, hash);
        }
        line = trim(line);
        if (line.empty()) {
            continue;
        }
        const std::size_t equals = line.find('=');
        if (equals == std::string_view::npos) {
            throw ConfigError(where.prefix() + "expected `key = value`, got `" + std::string(line) +
                              "`");
        }
        const std::string_view key = trim(line.substr(0, equals));
        const std::string_view value = trim(line.substr(equals + 1));
        if (key.empty() || value.empty()) {
            throw ConfigError(where.prefix() + "expected `key = value`, got `" + std::string(line) +
                              "`");
        }
        apply_setting(settings, key, value, where, base_dir);
    }
    return settings;
}

Settings read_config_file(const fs::path& path) {
    // A configuration file of more than a mebibyte is not one.
    constexpr std::uint64_t k_max_config_bytes = std::uint64_t{1} << 20;
    io::OpenOptions options;
    options.links = io::Links::follow;
    const Result<io::FileBytes> text = io::read_file(path, k_max_config_bytes, options);
    if (!text.ok())
        throw ConfigError("config file: " + text.error().message);
    return parse_config_text(text->view(), path.string(), absolute_form(path).parent_path());
}

Config resolve_config(const Settings& file, const Settings& flags, RunMode mode,
                      const fs::path& config_file) {
    Settings merged;
    merged.watch_dirs = flags.watch_dirs.empty() ? file.watch_dirs : flags.watch_dirs;
    merged.db_path = prefer(flags.db_path, file.db_path);
    merged.store_dir = prefer(flags.store_dir, file.store_dir);

    Config config;
    config.mode = mode;
    config.config_file = config_file;
    config.watch_dirs = resolve_watch_dirs(merged.watch_dirs);
    resolve_storage_paths(merged, config);
    config.threads = resolve_threads(prefer(flags.threads, file.threads));

    config.bits = resolve_bits("bits", prefer(flags.bits, file.bits), codec::k_default_bits,
                               codec::k_min_bits, codec::k_max_bits);
    config.attribute_bits = resolve_bits(
        "attribute_bits", prefer(flags.attribute_bits, file.attribute_bits),
        codec::k_default_attribute_bits, codec::k_min_attribute_bits, codec::k_max_attribute_bits);
    config.normal_bits = resolve_bits("normal_bits", prefer(flags.normal_bits, file.normal_bits),
                                      codec::k_default_normal_bits, codec::k_min_attribute_bits,
                                      codec::k_max_attribute_bits);
    config.exact_attributes = prefer(flags.exact_attributes, file.exact_attributes).value_or(false);
    const bool draco = prefer(flags.draco_baseline, file.draco_baseline).value_or(true);
    config.draco_baseline = draco ? DracoBaseline::yes : DracoBaseline::no;
    config.exact_positions = prefer(flags.exact_positions, file.exact_positions).value_or(false);

    const long long settle =
        prefer(flags.settle_ms, file.settle_ms).value_or(k_default_settle.count());
    if (settle < 0 || settle > k_max_settle.count()) {
        throw ConfigError("settle delay must be in 0.." + std::to_string(k_max_settle.count()) +
                          " ms, not " + std::to_string(settle));
    }
    config.settle = std::chrono::milliseconds(settle);

    const long long lease =
        prefer(flags.claim_lease_ms, file.claim_lease_ms).value_or(k_default_claim_lease.count());
    if (lease < k_min_claim_lease.count() || lease > k_max_claim_lease.count()) {
        throw ConfigError("claim lease must be in " + std::to_string(k_min_claim_lease.count()) +
                          ".." + std::to_string(k_max_claim_lease.count()) + " ms, not " +
                          std::to_string(lease));
    }
    config.claim_lease = std::chrono::milliseconds(lease);

    config.max_file_bytes =
        prefer(flags.max_file_bytes, file.max_file_bytes).value_or(io::k_default_max_file_bytes);
    if (config.max_file_bytes == 0)
        throw ConfigError("max_file_bytes must be at least 1");

    config.log_level = prefer(flags.log_level, file.log_level).value_or("info");
    if (std::find(k_log_levels.begin(), k_log_levels.end(), config.log_level) ==
        k_log_levels.end()) {
        throw ConfigError("log level `" + config.log_level +
                          "` is not one of trace, debug, info, warn, error, critical, off");
    }
    return config;
}

Config load_config(const Settings& flags, RunMode mode, const fs::path& config_file) {
    const Settings file = config_file.empty() ? Settings{} : read_config_file(config_file);
    return resolve_config(file, flags, mode, config_file);
}

}  // namespace pmc::daemon

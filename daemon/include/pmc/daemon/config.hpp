#pragma once
// pmcd's configuration: typed, validated once at start-up (and again on SIGHUP), from two
// sources. The file (--config FILE) holds `key = value` lines; flags on the command line win
// over it. The format and every key are documented in deploy/pmcd.conf.example.
//
// Errors: anything wrong with the configuration is a ConfigError whose message names the file
// and line (or the flag) and the problem. pmcd's main() catches it and exits with status 1.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "pmc/io/file.hpp"

namespace pmc::daemon {

class ConfigError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

enum class RunMode {
    watch,  // scan, then keep watching until SIGTERM/SIGINT
    once,   // scan, archive everything pending, exit
};

enum class DracoBaseline { yes, no };

inline constexpr int k_max_threads = 256;
inline constexpr std::chrono::milliseconds k_default_settle{1000};
inline constexpr std::chrono::milliseconds k_max_settle{600'000};
// A worker's claim on a file it archives lasts this long unless renewed (storage/claims.hpp):
// how long a file a dead worker held waits before another takes it over.
inline constexpr std::chrono::milliseconds k_default_claim_lease{60'000};
inline constexpr std::chrono::milliseconds k_min_claim_lease{1'000};
inline constexpr std::chrono::milliseconds k_max_claim_lease{86'400'000};

// One source of settings, before defaults: every field optional so that "not given" differs
// from "given as the default". parse_config_text() fills one from a file, main() from flags.
struct Settings {
    std::vector<std::filesystem::path> watch_dirs;  // `watch` may repeat
    std::optional<std::filesystem::path> db_path;   // or a PostgreSQL URI, kept as given
    std::optional<std::filesystem::path> store_dir;
    std::optional<int> threads;
    std::optional<int> bits;
    std::optional<bool> draco_baseline;
    std::optional<bool> exact_positions;
    std::optional<int> attribute_bits;
    std::optional<int> normal_bits;
    std::optional<bool> exact_attributes;
    std::optional<long long> settle_ms;
    std::optional<long long> claim_lease_ms;
    std::optional<std::uint64_t> max_file_bytes;
    std::optional<std::string> log_level;
};

// The resolved configuration the daemon runs with.
struct Config {
    std::vector<std::filesystem::path> watch_dirs;  // absolute, canonical, none inside another
    // Empty: storage's default (paths.hpp). A SQLite path is absolute; a PostgreSQL URI
    // (storage::CatalogLocation) is carried untouched and never shown as it is (its password).
    std::filesystem::path db_path;
    std::filesystem::path store_dir;  // empty: storage's default (paths.hpp)
    int threads = 1;                  // encode tasks running at once
    int bits = 12;                    // quantization bits per axis
    DracoBaseline draco_baseline = DracoBaseline::yes;
    // Streams restore every coordinate bit for bit (codec::EncodeOptions::exact_positions).
    bool exact_positions = false;
    // Attribute precision (codec::EncodeOptions::attribute_bits, normal_bits, exact_attributes).
    int attribute_bits = 12;
    int normal_bits = 10;
    bool exact_attributes = false;
    std::chrono::milliseconds settle = k_default_settle;
    std::chrono::milliseconds claim_lease = k_default_claim_lease;
    // Mesh files larger than this are refused unread (pmc/io/file.hpp).
    std::uint64_t max_file_bytes = io::k_default_max_file_bytes;
    std::string log_level = "info";
    RunMode mode = RunMode::watch;
    std::filesystem::path config_file;  // empty when none was given

    // Meshes read, encoded or waiting for the writer at any moment: bounds memory.
    std::size_t max_in_flight() const { return static_cast<std::size_t>(threads) * 2; }
};

// Parses `key = value` lines. `origin` names the text in errors ("pmcd.conf"). Relative paths
// are resolved against `base_dir` (the config file's directory). Throws ConfigError for an
// unknown key, a malformed line or value, or a scalar key given twice.
Settings parse_config_text(std::string_view text, const std::string& origin,
                           const std::filesystem::path& base_dir);

// Reads and parses a config file (through the file layer, following a link to it: an
// administrator may keep it elsewhere). Throws ConfigError when it cannot be read.
Settings read_config_file(const std::filesystem::path& path);

// Merges the file's settings under the flags' (a flag wins; --watch on the command line
// replaces the file's watch list), applies defaults and validates: watch directories exist and
// none lies inside another; the catalog and store are not inside a watched directory; threads
// in 1..k_max_threads (default: the hardware's concurrency); bits, attribute_bits and
// normal_bits in the codec's ranges; settle
// delay in 0..k_max_settle; max_file_bytes at least 1; a known log level. Throws ConfigError.
Config resolve_config(const Settings& file, const Settings& flags, RunMode mode,
                      const std::filesystem::path& config_file);

// read_config_file(config_file) when one is given, then resolve_config().
Config load_config(const Settings& flags, RunMode mode, const std::filesystem::path& config_file);

}  // namespace pmc::daemon

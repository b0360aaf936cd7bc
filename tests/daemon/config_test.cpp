// pmcd's configuration: the `key = value` file format, flags over the file, and the checks
// made at start-up.
#include "pmc/daemon/config.hpp"
#include "pmc/codec/codec.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace pmc::daemon {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& action) {
    try {
        action();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "no error";
}

class ConfigTest : public test::TempDirTest {
  protected:
    void SetUp() override {
        fs::create_directories(watched());
        fs::create_directories(temp_path() / "other");
    }
    fs::path watched() const { return temp_path() / "watched"; }

    Settings flags_with_db() const {
        Settings flags;
        flags.db_path = temp_path() / "state" / "catalog.sqlite";
        return flags;
    }
    Settings flags_with_db_and(const fs::path& watch) const {
        Settings flags = flags_with_db();
        flags.watch_dirs = {watch};
        return flags;
    }
    Config resolve(const Settings& file, const Settings& flags) const {
        return resolve_config(file, flags, RunMode::watch, {});
    }
};

TEST_F(ConfigTest, ParsesKeysCommentsAndBlankLines) {
    const Settings settings = parse_config_text(
        "# pmcd\n\nwatch = /a\nwatch=/b   # the second\n  threads = 3\nbits = 14\n"
        "draco_baseline = no\nsettle_ms = 250\nclaim_lease_ms = 30000\nlog_level = debug\ndb = "
        "/var/x.sqlite\n"
        "store = /var/streams\nmax_file_bytes = 3Mi\nexact_positions = yes\n",
        "test.conf", "/etc/pmc");
    EXPECT_EQ(settings.watch_dirs, (std::vector<fs::path>{"/a", "/b"}));
    EXPECT_EQ(settings.threads, 3);
    EXPECT_EQ(settings.bits, 14);
    EXPECT_EQ(settings.draco_baseline, false);
    EXPECT_EQ(settings.settle_ms, 250);
    EXPECT_EQ(settings.claim_lease_ms, 30000);
    EXPECT_EQ(settings.log_level, "debug");
    EXPECT_EQ(settings.db_path, fs::path("/var/x.sqlite"));
    EXPECT_EQ(settings.store_dir, fs::path("/var/streams"));
    EXPECT_EQ(settings.max_file_bytes, 3u << 20);
    EXPECT_EQ(settings.exact_positions, true);
}

TEST_F(ConfigTest, RelativePathsAreRelativeToTheConfigFile) {
    const Settings settings =
        parse_config_text("watch = meshes\ndb = state/c.sqlite\n", "test.conf", "/etc/pmc");
    EXPECT_EQ(settings.watch_dirs.at(0), fs::path("/etc/pmc/meshes"));
    EXPECT_EQ(settings.db_path, fs::path("/etc/pmc/state/c.sqlite"));

    std::ofstream(temp_path() / "pmcd.conf") << "watch = watched\n";
    EXPECT_EQ(read_config_file(temp_path() / "pmcd.conf").watch_dirs.at(0),
              fs::canonical(temp_path()) / "watched");
}

TEST_F(ConfigTest, ErrorsNameTheLineAndTheProblem) {
    const auto parse = [](const char* text) {
        return error_of([&] { parse_config_text(text, "pmcd.conf", "/"); });
    };
    EXPECT_EQ(parse("watch = /a\nthreds = 2\n").rfind("pmcd.conf:2: unknown key `threds`", 0), 0u);
    EXPECT_EQ(parse("just words\n"), "pmcd.conf:1: expected `key = value`, got `just words`");
    EXPECT_EQ(parse("bits =\n"), "pmcd.conf:1: expected `key = value`, got `bits =`");
    EXPECT_EQ(parse("threads = two\n"), "pmcd.conf:1: `threads` needs an integer, not `two`");
    EXPECT_EQ(parse("draco_baseline = maybe\n"),
              "pmcd.conf:1: `draco_baseline` needs yes or no, not `maybe`");
    EXPECT_EQ(parse("bits = 12\n\nbits = 13\n"), "pmcd.conf:3: `bits` is given twice");
    EXPECT_NE(error_of([&] { read_config_file(temp_path() / "absent.conf"); })
                  .find("cannot open '" + (temp_path() / "absent.conf").string() +
                        "': No such file or directory"),
              std::string::npos);
    EXPECT_EQ(parse("max_file_bytes = lots\n").substr(0, 32), "pmcd.conf:1: `max_file_bytes`: i");
}

TEST_F(ConfigTest, FlagsWinOverTheFileAndWatchFlagsReplaceTheFilesList) {
    Settings file;
    file.watch_dirs = {temp_path() / "other"};
    file.threads = 3;
    file.bits = 10;
    file.settle_ms = 50;
    file.claim_lease_ms = 9000;
    Settings flags = flags_with_db();
    flags.threads = 2;
    flags.claim_lease_ms = 4000;
    flags.watch_dirs = {watched()};

    const Config config = resolve(file, flags);
    EXPECT_EQ(config.watch_dirs, (std::vector<fs::path>{fs::canonical(watched())}));
    EXPECT_EQ(config.threads, 2);
    EXPECT_EQ(config.bits, 10);
    EXPECT_EQ(config.settle.count(), 50);
    EXPECT_EQ(config.claim_lease.count(), 4000);
    EXPECT_EQ(config.max_in_flight(), 4u);

    flags.watch_dirs.clear();
    EXPECT_EQ(resolve(file, flags).watch_dirs,
              (std::vector<fs::path>{fs::canonical(temp_path() / "other")}));
}

// A PostgreSQL catalog is a URI, not a path: neither relative to the config file nor made
// absolute, and its "//" and "?host=/dir" survive both the file and the flag.
TEST_F(ConfigTest, APostgresCatalogUriPassesThroughUntouched) {
    const std::string uri = "postgresql://pmc@/pmc?host=/run//pg&connect_timeout=5";
    const Settings settings = parse_config_text("db = " + uri + "\n", "test.conf", "/etc/pmc");
    EXPECT_EQ(settings.db_path->native(), uri);
    Settings flags;
    flags.watch_dirs = {watched()};
    EXPECT_EQ(resolve(settings, flags).db_path.native(), uri);
    flags.db_path = fs::path("postgres://other@db.example/pmc");
    EXPECT_EQ(resolve(settings, flags).db_path.native(), "postgres://other@db.example/pmc");
}

TEST_F(ConfigTest, DefaultsApplyWhenNothingIsGiven) {
    Settings flags = flags_with_db();
    flags.watch_dirs = {watched()};
    const Config config = resolve({}, flags);
    EXPECT_GE(config.threads, 1);
    EXPECT_EQ(config.bits, 12);
    EXPECT_EQ(config.settle, k_default_settle);
    EXPECT_EQ(config.claim_lease, k_default_claim_lease);
    EXPECT_EQ(config.draco_baseline, DracoBaseline::yes);
    EXPECT_FALSE(config.exact_positions);
    EXPECT_EQ(config.log_level, "info");
    EXPECT_EQ(config.db_path, fs::canonical(temp_path()) / "state" / "catalog.sqlite");
}

TEST_F(ConfigTest, RejectsWhatTheDaemonCannotRunWith) {
    const auto fails_with = [&](const std::function<void(Settings&)>& change) {
        Settings flags = flags_with_db();
        flags.watch_dirs = {watched()};
        change(flags);
        return error_of([&] { resolve({}, flags); });
    };
    EXPECT_NE(fails_with([](Settings& s) { s.watch_dirs.clear(); }).find("no directory to watch"),
              std::string::npos);
    EXPECT_NE(fails_with([&](Settings& s) {
                  s.watch_dirs = {temp_path() / "missing"};
              }).find("watch directory"),
              std::string::npos);
    EXPECT_NE(fails_with([&](Settings& s) {
                  s.watch_dirs.push_back(watched() / "..");
              }).find("lies inside"),
              std::string::npos);
    EXPECT_NE(fails_with([&](Settings& s) {
                  s.db_path = watched() / "c.sqlite";
              }).find("never writes under watched directories"),
              std::string::npos);
    EXPECT_NE(fails_with([&](Settings& s) {
                  s.store_dir = watched() / "streams";
              }).find("the stream store"),
              std::string::npos);
    EXPECT_NE(fails_with([](Settings& s) { s.threads = 0; }).find("threads must be in"),
              std::string::npos);
    EXPECT_NE(fails_with([](Settings& s) { s.threads = k_max_threads + 1; }).find("threads"),
              std::string::npos);
    EXPECT_NE(fails_with([](Settings& s) { s.bits = 3; }).find("bits must be in"),
              std::string::npos);
    EXPECT_NE(fails_with([](Settings& s) { s.settle_ms = -1; }).find("settle delay"),
              std::string::npos);
    EXPECT_NE(fails_with([](Settings& s) { s.claim_lease_ms = 999; }).find("claim lease"),
              std::string::npos);
    EXPECT_NE(fails_with([](Settings& s) { s.log_level = "loud"; }).find("log level"),
              std::string::npos);
}

TEST_F(ConfigTest, AttributePrecisionFromTheFileUnderTheFlags) {
    const Settings file = parse_config_text(
        "attribute_bits = 16\nnormal_bits = 12\nexact_attributes = yes\n", "pmcd.conf", {});
    EXPECT_EQ(file.attribute_bits, 16);
    EXPECT_EQ(file.normal_bits, 12);
    EXPECT_EQ(file.exact_attributes, true);
    Settings flags = flags_with_db();
    flags.watch_dirs = {watched()};
    flags.normal_bits = 8;
    const Config config = resolve(file, flags);
    EXPECT_EQ(config.attribute_bits, 16);
    EXPECT_EQ(config.normal_bits, 8);
    EXPECT_TRUE(config.exact_attributes);

    const Config defaults = resolve({}, flags_with_db_and(watched()));
    EXPECT_EQ(defaults.attribute_bits, codec::k_default_attribute_bits);
    EXPECT_EQ(defaults.normal_bits, codec::k_default_normal_bits);
    EXPECT_FALSE(defaults.exact_attributes);

    flags.attribute_bits = codec::k_max_attribute_bits + 1;
    EXPECT_NE(error_of([&] { resolve({}, flags); }).find("attribute_bits must be in 4..24, not 25"),
              std::string::npos);
    flags.attribute_bits.reset();
    flags.normal_bits = 3;
    EXPECT_NE(error_of([&] { resolve({}, flags); }).find("normal_bits must be in 4..24, not 3"),
              std::string::npos);
}

TEST_F(ConfigTest, DuplicateWatchDirectoriesCollapse) {
    Settings flags = flags_with_db();
    flags.watch_dirs = {watched(), watched() / ".", temp_path() / "other"};
    EXPECT_EQ(resolve({}, flags).watch_dirs.size(), 2u);
}

}  // namespace
}  // namespace pmc::daemon

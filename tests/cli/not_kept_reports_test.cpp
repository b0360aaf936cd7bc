// What a source holds that pmc does not keep, as the user sees it (issue #16, item 5): the
// warning `pmc encode` and `pmc add` print, the mark in `pmc list`, the items in `pmc show`,
// and the `not_kept` arrays of their JSON. The real binaries on generated files.

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "file_warnings.hpp"
#include "json_reader.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "temp_dir.hpp"

namespace pmc::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::vector<std::string> k_expected_items = {
    "OBJ texture coordinates (vt, 3 lines)",
    "OBJ groups (g, 1 line)",
};

class NotKeptReports : public TempDirTest {
  protected:
    fs::path db() const { return temp_path() / "state" / "catalog.sqlite"; }

    ChildRun pmc(std::vector<std::string> args) {
        args.insert(args.begin(), binary("cli/pmc"));
        ChildOptions options;
        options.timeout = 60s;
        return run_child(args, options);
    }

    // A tetrahedron with texture coordinates and a group, which the archive does not keep.
    fs::path textured_file() {
        std::string text = io::format_mesh(io::synthetic::tetrahedron(), io::MeshFormat::obj);
        text += "vt 0 0\nvt 1 0\nvt 0 1\ng top\n";
        return temp_dir().write_file("tet.obj", text);
    }
    fs::path plain_file() {
        const fs::path path = temp_path() / "plain.off";
        EXPECT_TRUE(io::write_mesh_file(io::synthetic::tetrahedron(), path).ok());
        return path;
    }

    JsonValue json_of(const std::vector<std::string>& args) {
        const ChildRun run = pmc(args);
        EXPECT_EQ(run.exit_code, 0) << run.err;
        JsonParse parsed = parse_json(run.out);
        EXPECT_TRUE(parsed.value) << parsed.error << " in:\n" << run.out;
        return parsed.value ? std::move(*parsed.value) : JsonValue{};
    }
};

std::vector<std::string> strings_of(const JsonValue& array) {
    std::vector<std::string> items;
    for (const JsonValue& item : array.as_array())
        items.push_back(item.as_string());
    return items;
}

TEST_F(NotKeptReports, EncodeWarnsNamingEachItemAndStillSucceeds) {
    const fs::path input = textured_file();
    const ChildRun run = pmc({"encode", input.string(), "-o", (temp_path() / "t.pmc").string()});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.err.find("warning: " + input.string() +
                           ": not kept: OBJ texture coordinates (vt, 3 lines); "
                           "OBJ groups (g, 1 line)\n"),
              std::string::npos)
        << run.err;
    const ChildRun plain =
        pmc({"encode", plain_file().string(), "-o", (temp_path() / "p.pmc").string()});
    ASSERT_EQ(plain.exit_code, 0) << plain.err;
    EXPECT_EQ(plain.err.find("warning"), std::string::npos) << plain.err;
}

TEST_F(NotKeptReports, AddWarnsAndTheCatalogListsTheItems) {
    const fs::path textured = textured_file();
    const ChildRun added = pmc({"add", "--no-draco-baseline", "--db", db().string(),
                                textured.string(), plain_file().string()});
    ASSERT_EQ(added.exit_code, 0) << added.out << added.err;
    EXPECT_NE(added.err.find("warning: " + textured.string() + ": not kept: OBJ texture"),
              std::string::npos)
        << added.err;
    EXPECT_EQ(added.err.find("plain.off"), std::string::npos) << added.err;

    const ChildRun list = pmc({"list", "--db", db().string()});
    ASSERT_EQ(list.exit_code, 0) << list.err;
    EXPECT_NE(list.out.find("archived+"), std::string::npos) << list.out;
    EXPECT_NE(list.out.find("  tet: OBJ texture coordinates (vt, 3 lines); OBJ groups (g, 1 line)"),
              std::string::npos)
        << list.out;
    EXPECT_EQ(list.out.find("  plain:"), std::string::npos) << list.out;

    const JsonValue entries = json_of({"list", "--db", db().string(), "--json"});
    ASSERT_EQ(entries.as_array().size(), 2u);
    for (const JsonValue& entry : entries.as_array()) {
        const std::string& name = entry["name"].as_string();
        EXPECT_EQ(strings_of(entry["not_kept"]),
                  name == "tet" ? k_expected_items : std::vector<std::string>{})
            << name;
    }

    const ChildRun show = pmc({"show", "tet", "--db", db().string()});
    ASSERT_EQ(show.exit_code, 0) << show.err;
    EXPECT_NE(show.out.find("not kept:         OBJ texture coordinates (vt, 3 lines)\n"
                            "                  OBJ groups (g, 1 line)\n"),
              std::string::npos)
        << show.out;
    const JsonValue shown = json_of({"show", "tet", "--db", db().string(), "--json"});
    EXPECT_EQ(strings_of(shown["not_kept"]), k_expected_items);
}

TEST(FileWarnings, OneLinePerFileWithTheItemsEscaped) {
    std::ostringstream out;
    cli::warn_loss(out, "a\nb.off", cli::Loss::not_written,
                   {"OFF cannot hold lines (3 lines dropped)", "x\ty"});
    EXPECT_EQ(out.str(),
              "warning: a\\nb.off: not written: OFF cannot hold lines (3 lines dropped); x\\ty\n");
    std::ostringstream quiet;
    cli::warn_loss(quiet, "c.obj", cli::Loss::not_kept, {});
    EXPECT_EQ(quiet.str(), "");
}

}  // namespace
}  // namespace pmc::test

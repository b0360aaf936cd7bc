// `pmc add --shard K/N --files-from LIST`: N processes given the same list (a Slurm job array,
// a Kubernetes indexed Job) archive each file exactly once between them, shards chosen by the
// name the catalog will hold, so the split is the same wherever the paths are mounted.

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "temp_dir.hpp"

namespace pmc::test {
namespace {

namespace fs = std::filesystem;

class AddShards : public TempDirTest {
  protected:
    // `count` small meshes under <temp>/meshes/a and /b, listed one a line in <temp>/list.txt.
    fs::path make_meshes(int count) {
        std::ofstream list(temp_path() / "list.txt");
        for (int i = 0; i < count; ++i) {
            const fs::path dir = temp_path() / "meshes" / (i % 2 ? "a" : "b");
            fs::create_directories(dir);
            std::string name = "m";
            name += std::to_string(i);
            name += ".off";
            const fs::path file = dir / name;
            EXPECT_TRUE(io::write_mesh_file(io::synthetic::quad_torus(6 + i, 4), file).ok());
            list << file.string() << '\n';
        }
        return temp_path() / "list.txt";
    }
    ChildRun add(const std::vector<std::string>& extra) {
        std::vector<std::string> argv = {binary("cli/pmc"),
                                         "add",
                                         "--no-draco-baseline",
                                         "--db",
                                         (temp_path() / "catalog.sqlite").string(),
                                         "--root",
                                         (temp_path() / "meshes").string()};
        argv.insert(argv.end(), extra.begin(), extra.end());
        return run_child(argv);
    }
    // The names a run printed as archived.
    static std::set<std::string> archived(const ChildRun& run) {
        std::set<std::string> names;
        std::istringstream lines(run.out);
        for (std::string line; std::getline(lines, line);) {
            if (line.rfind("archived  ", 0) == 0)
                names.insert(line.substr(10, line.find(':') - 10));
        }
        return names;
    }
};

TEST_F(AddShards, ThreeShardsArchiveEveryFileOnce) {
    const fs::path list = make_meshes(12);
    std::set<std::string> all;
    std::size_t total = 0;
    for (int k = 0; k < 3; ++k) {
        std::string shard = std::to_string(k);
        shard.append("/3");
        const ChildRun run = add({"--shard", shard, "--files-from", list.string()});
        ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
        EXPECT_NE(run.err.find(std::string("shard ").append(shard).append(": ")), std::string::npos)
            << run.err;
        const std::set<std::string> names = archived(run);
        total += names.size();
        all.insert(names.begin(), names.end());
    }
    EXPECT_EQ(total, 12u) << "each file in exactly one shard";
    EXPECT_EQ(all.size(), 12u);
    EXPECT_TRUE(all.count("a/m1") && all.count("b/m0")) << "names relative to --root";
    // Run again: every shard finds its files unchanged and archives nothing.
    for (int k = 0; k < 3; ++k) {
        std::string shard = std::to_string(k);
        shard.append("/3");
        const ChildRun again = add({"--shard", shard, "--files-from", list.string()});
        ASSERT_EQ(again.exit_code, 0) << again.err;
        EXPECT_TRUE(archived(again).empty()) << again.out;
    }
}

TEST_F(AddShards, OneShardOfOneIsEveryFileAndPositionalFilesJoinTheList) {
    const fs::path list = make_meshes(3);
    const fs::path extra = temp_path() / "meshes" / "extra.off";
    ASSERT_TRUE(io::write_mesh_file(io::synthetic::quad_torus(5, 3), extra).ok());
    const ChildRun run = add({"--shard", "0/1", "--files-from", list.string(), extra.string()});
    ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
    EXPECT_EQ(archived(run).size(), 4u) << run.out;
}

TEST_F(AddShards, BadShardsAndMissingListsAreClearErrors) {
    make_meshes(1);
    for (const char* bad : {"3/3", "1", "a/2", "0/0", "-1/2", "1/2/3"}) {
        const ChildRun run = add({"--shard", bad, (temp_path() / "list.txt").string()});
        EXPECT_EQ(run.exit_code, 2) << bad << ": " << run.err;
        EXPECT_NE(run.err.find("--shard"), std::string::npos) << run.err;
    }
    const ChildRun missing = add({"--files-from", (temp_path() / "nope.txt").string()});
    EXPECT_NE(missing.exit_code, 0);
    EXPECT_NE(missing.err.find("nope.txt"), std::string::npos) << missing.err;
    const ChildRun nothing = add({});
    EXPECT_EQ(nothing.exit_code, 2) << nothing.err;
}

}  // namespace
}  // namespace pmc::test

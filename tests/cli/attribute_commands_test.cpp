// The attribute side of the commands (issue #17): the precision flags of pmc encode, pmc add and
// pmc bench, --no-attributes in pmc decode and pmc-get, the attribute list of pmc info, the
// warnings for what an output format cannot hold, and pmc bench beside Draco with attributes.
// The real binaries on a PLY written here with vertex colours (uchar) and a float property.
//
// Some of these need the codec to code attributes and the PLY reader to read them (both land
// apart from these commands): those say so above their TEST.

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "json_reader.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "temp_dir.hpp"

namespace pmc::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class AttributeCommands : public TempDirTest {
  protected:
    ChildRun run(const std::string& program, const std::vector<std::string>& args) {
        std::vector<std::string> argv = {binary(program)};
        argv.insert(argv.end(), args.begin(), args.end());
        ChildOptions options;
        options.timeout = 120s;
        return run_child(argv, options);
    }
    ChildRun pmc(std::vector<std::string> args) { return run("cli/pmc", std::move(args)); }
    ChildRun pmc_get(std::vector<std::string> args) { return run("cli/pmc-get", std::move(args)); }

    std::string path(const std::string& name) const { return (temp_path() / name).string(); }
    std::string db() const { return path("state/catalog.sqlite"); }

    JsonValue json_of(std::vector<std::string> args) {
        const ChildRun ran = pmc(std::move(args));
        EXPECT_EQ(ran.exit_code, 0) << ran.err;
        JsonParse parsed = parse_json(ran.out);
        EXPECT_TRUE(parsed.value) << parsed.error << " in:\n" << ran.out;
        return parsed.value ? std::move(*parsed.value) : JsonValue{};
    }

    // A sphere as ASCII PLY with per-vertex red green blue (uchar) and confidence (float).
    fs::path coloured_ply() {
        const Mesh sphere = io::synthetic::triangle_sphere(2);
        std::ostringstream text;
        text << "ply\nformat ascii 1.0\nelement vertex " << sphere.vertex_count()
             << "\nproperty float x\nproperty float y\nproperty float z\n"
                "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                "property float confidence\nelement face "
             << sphere.face_count() << "\nproperty list uchar int vertex_indices\nend_header\n";
        for (std::size_t v = 0; v < sphere.vertex_count(); ++v) {
            const Vec3d& p = sphere.positions[v];
            text << p[0] << ' ' << p[1] << ' ' << p[2] << ' ' << v * 7 % 256 << ' ' << v * 13 % 256
                 << ' ' << v * 29 % 256 << ' ' << std::sin(double(v)) << '\n';
        }
        for (std::size_t f = 0; f < sphere.face_count(); ++f) {
            text << sphere.face_degree(f);
            for (const std::uint32_t v : sphere.face(f))
                text << ' ' << v;
            text << '\n';
        }
        return temp_dir().write_file("coloured.ply", text.str());
    }
    fs::path plain_off() {
        const fs::path file = temp_path() / "plain.off";
        EXPECT_TRUE(io::write_mesh_file(io::synthetic::triangle_sphere(2), file).ok());
        return file;
    }

    Mesh read_back(const std::string& file) {
        Result<Mesh> mesh = io::read_mesh_file(file);
        EXPECT_TRUE(mesh.ok()) << mesh.error().message;
        return mesh.ok() ? std::move(mesh).value() : Mesh{};
    }
};

TEST_F(AttributeCommands, PrecisionFlagsOutsideTheCodecsRangeAreUsageErrors) {
    const std::string input = plain_off().string();
    EXPECT_EQ(pmc({"encode", input, "-o", path("a.pmc"), "--attribute-bits", "3"}).exit_code, 2);
    EXPECT_EQ(pmc({"encode", input, "-o", path("a.pmc"), "--normal-bits", "25"}).exit_code, 2);
    EXPECT_FALSE(fs::exists(path("a.pmc")));
    EXPECT_EQ(pmc({"add", input, "--db", db(), "--attribute-bits", "25"}).exit_code, 2);
    EXPECT_EQ(pmc({"bench", input, "--normal-bits", "3"}).exit_code, 2);
    EXPECT_EQ(pmc({"encode", input, "-o", path("a.pmc"), "--attribute-bits", "4", "--normal-bits",
                   "24", "--exact-attributes"})
                  .exit_code,
              0);
}

TEST_F(AttributeCommands, InfoOfAPositionsOnlyStreamListsNoAttributes) {
    ASSERT_EQ(pmc({"encode", plain_off().string(), "-o", path("plain.pmc")}).exit_code, 0);
    const JsonValue info = json_of({"info", path("plain.pmc"), "--json"});
    EXPECT_TRUE(info["attributes"].as_array().empty());
    EXPECT_EQ(info["metadata_lines"].as_uint(), 0u);
    for (const JsonValue& lod : info["lods"].as_array())
        EXPECT_EQ(lod["attribute_bytes"].as_uint(), 0u);
    const ChildRun text = pmc({"info", path("plain.pmc")});
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find("attributes: 0, metadata lines: 0"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("attr bytes"), std::string::npos) << text.out;
}

TEST_F(AttributeCommands, BenchOfPositionsOnlyMeshesHasNoAttributeFigures) {
    const JsonValue report = json_of({"bench", plain_off().string(), "--json", "--runs", "1"});
    EXPECT_TRUE(report["meshes"][0]["attributes"].is_null());
    EXPECT_EQ(report["summary"]["attributes"]["meshes"].as_uint(), 0u);
    EXPECT_TRUE(report["summary"]["attributes"]["median_ratio"].is_null());
    EXPECT_EQ(report["summary"]["attribute_bits"].as_uint(), 12u);
    const ChildRun text = pmc({"bench", plain_off().string(), "--runs", "1"});
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_EQ(text.out.find("with attributes"), std::string::npos) << text.out;
}

}  // namespace
}  // namespace pmc::test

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

// Needs the codec to record the precision options in the stream.
TEST_F(AttributeCommands, EncodeRecordsTheAttributePrecisionInTheStream) {
    const std::string input = coloured_ply().string();
    ASSERT_EQ(pmc({"encode", input, "-o", path("default.pmc")}).exit_code, 0);
    const JsonValue defaults = json_of({"info", path("default.pmc"), "--json"});
    EXPECT_EQ(defaults["options"]["attribute_bits"].as_uint(), 12u);
    EXPECT_EQ(defaults["options"]["normal_bits"].as_uint(), 10u);
    EXPECT_FALSE(defaults["options"]["exact_attributes"].as_bool());

    // The stream records each attribute's coding (format.hpp), so the options it can show are
    // those some attribute uses: the file has a float property, and no normals.
    const ChildRun encoded =
        pmc({"encode", input, "-o", path("chosen.pmc"), "--attribute-bits", "16"});
    ASSERT_EQ(encoded.exit_code, 0) << encoded.err;
    const JsonValue chosen = json_of({"info", path("chosen.pmc"), "--json"});
    EXPECT_EQ(chosen["options"]["attribute_bits"].as_uint(), 16u);
    EXPECT_FALSE(chosen["options"]["exact_attributes"].as_bool());

    const ChildRun exact = pmc(
        {"encode", input, "-o", path("exact.pmc"), "--attribute-bits", "16", "--exact-attributes"});
    ASSERT_EQ(exact.exit_code, 0) << exact.err;
    const JsonValue exact_info = json_of({"info", path("exact.pmc"), "--json"});
    EXPECT_TRUE(exact_info["options"]["exact_attributes"].as_bool());
}

// Needs the PLY reader to read the attributes and the codec to code them.
TEST_F(AttributeCommands, InfoListsEachAttributeAndItsBytesPerLod) {
    ASSERT_EQ(
        pmc({"encode", coloured_ply().string(), "-o", path("c.pmc"), "--attribute-bits", "14"})
            .exit_code,
        0);
    const JsonValue info = json_of({"info", path("c.pmc"), "--json"});
    const auto& attributes = info["attributes"].as_array();
    ASSERT_EQ(attributes.size(), 2u);
    EXPECT_EQ(attributes[0]["meaning"].as_string(), "colour");
    EXPECT_EQ(attributes[0]["scope"].as_string(), "vertex");
    EXPECT_EQ(attributes[0]["type"].as_string(), "u8");
    EXPECT_EQ(attributes[0]["components"].as_uint(), 3u);
    EXPECT_EQ(attributes[0]["coding"].as_string(), "integer");
    EXPECT_TRUE(attributes[0]["progressive"].as_bool());
    EXPECT_EQ(attributes[1]["name"].as_string(), "confidence");
    EXPECT_EQ(attributes[1]["meaning"].as_string(), "scalar");
    EXPECT_EQ(attributes[1]["type"].as_string(), "f32");
    EXPECT_EQ(attributes[1]["coding"].as_string(), "quantized");
    EXPECT_EQ(attributes[1]["bits"].as_uint(), 14u);
    std::uint64_t attribute_bytes = 0;
    for (const JsonValue& lod : info["lods"].as_array())
        attribute_bytes += lod["attribute_bytes"].as_uint();
    EXPECT_GT(attribute_bytes, 0u);

    const ChildRun text = pmc({"info", path("c.pmc")});
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find("confidence: scalar, per vertex, 1 x f32, quantized 14 bits"),
              std::string::npos)
        << text.out;
}

// Needs the PLY reader and writer to carry the attributes and the codec to code them.
TEST_F(AttributeCommands, DecodeGivesTheAttributesUnlessToldNotTo) {
    ASSERT_EQ(pmc({"encode", coloured_ply().string(), "-o", path("c.pmc")}).exit_code, 0);
    const ChildRun with = pmc({"decode", path("c.pmc"), "-o", path("with.ply")});
    ASSERT_EQ(with.exit_code, 0) << with.err;
    const ChildRun without =
        pmc({"decode", path("c.pmc"), "-o", path("without.ply"), "--no-attributes"});
    ASSERT_EQ(without.exit_code, 0) << without.err;
    const Mesh full = read_back(path("with.ply"));
    const Mesh bare = read_back(path("without.ply"));
    EXPECT_EQ(full.attributes.size(), 2u);
    for (const MeshAttribute& attribute : full.attributes)
        EXPECT_EQ(attribute.rows(), full.vertex_count()) << attribute.name;
    EXPECT_TRUE(bare.attributes.empty());
    EXPECT_EQ(bare.positions, full.positions);
    EXPECT_EQ(bare.face_indices, full.face_indices);
}

// Needs the codec (the decoded mesh has colours) and the writers' not_written() for them.
TEST_F(AttributeCommands, DecodeWarnsAboutAttributesTheFormatCannotHold) {
    ASSERT_EQ(pmc({"encode", coloured_ply().string(), "-o", path("c.pmc")}).exit_code, 0);
    const ChildRun to_obj = pmc({"decode", path("c.pmc"), "-o", path("c.obj")});
    ASSERT_EQ(to_obj.exit_code, 0) << to_obj.err;
    EXPECT_NE(to_obj.err.find("warning: " + path("c.obj") + ": not written: "), std::string::npos)
        << to_obj.err;
    const ChildRun bare = pmc({"decode", path("c.pmc"), "-o", path("bare.obj"), "--no-attributes"});
    ASSERT_EQ(bare.exit_code, 0) << bare.err;
    EXPECT_EQ(bare.err.find("not written"), std::string::npos) << bare.err;
}

// Needs the PLY reader and writer to carry the attributes and the codec to code them.
TEST_F(AttributeCommands, PmcGetGivesTheAttributesUnlessToldNotTo) {
    const ChildRun added = pmc({"add", coloured_ply().string(), "--db", db(), "--no-draco-baseline",
                                "--attribute-bits", "10"});
    ASSERT_EQ(added.exit_code, 0) << added.err << added.out;
    const ChildRun with = pmc_get({"coloured", "--db", db(), "-o", path("with.ply")});
    ASSERT_EQ(with.exit_code, 0) << with.err;
    const ChildRun without =
        pmc_get({"coloured", "--db", db(), "-o", path("without.ply"), "--no-attributes"});
    ASSERT_EQ(without.exit_code, 0) << without.err;
    EXPECT_EQ(read_back(path("with.ply")).attributes.size(), 2u);
    EXPECT_TRUE(read_back(path("without.ply")).attributes.empty());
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

// Needs the PLY reader to read the attributes (the Draco side needs nothing else).
TEST_F(AttributeCommands, BenchComparesWithDracoHoldingTheSameAttributes) {
    const std::string input = coloured_ply().string();
    const JsonValue report = json_of({"bench", input, "--json", "--runs", "1"});
    const JsonValue& row = report["meshes"][0];
    ASSERT_TRUE(row["error"].is_null()) << row["error"].as_string();
    const JsonValue& attributes = row["attributes"];
    ASSERT_FALSE(attributes.is_null());
    EXPECT_EQ(attributes["count"].as_uint(), 2u);
    EXPECT_EQ(attributes["draco"]["level"].as_uint(), 10u);
    // Draco holding the colours and the property needs more than Draco with positions alone.
    EXPECT_GT(attributes["draco"]["bytes"].as_uint(), row["draco"][1]["bytes"].as_uint());
    const auto& in_draco = attributes["draco"]["in_draco"].as_array();
    ASSERT_EQ(in_draco.size(), 2u);
    EXPECT_EQ(in_draco[0]["draco_type"].as_string(), "COLOR");
    EXPECT_EQ(in_draco[0]["quantization_bits"].as_uint(), 0u);
    EXPECT_EQ(in_draco[1]["draco_type"].as_string(), "GENERIC");
    EXPECT_EQ(in_draco[1]["quantization_bits"].as_uint(), 12u);
    EXPECT_EQ(report["summary"]["attributes"]["meshes"].as_uint(), 1u);
    EXPECT_DOUBLE_EQ(report["summary"]["attributes"]["median_ratio"].as_double(),
                     attributes["ratio"].as_double());

    // --attribute-bits reaches Draco's quantization (and pmc's).
    const JsonValue coarse =
        json_of({"bench", input, "--json", "--runs", "1", "--attribute-bits", "4"});
    const JsonValue& coarse_attributes = coarse["meshes"][0]["attributes"];
    EXPECT_EQ(coarse_attributes["draco"]["in_draco"][1]["quantization_bits"].as_uint(), 4u);
    EXPECT_LT(coarse_attributes["draco"]["bytes"].as_uint(),
              attributes["draco"]["bytes"].as_uint());

    const ChildRun text = pmc({"bench", input, "--runs", "1"});
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find("meshes with attributes"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("attribute meshes"), std::string::npos) << text.out;
}

// Needs the codec to code the attributes (their share of pmc's stream).
TEST_F(AttributeCommands, BenchReportsTheAttributesShareOfPmcsStream) {
    const std::string input = coloured_ply().string();
    const JsonValue report = json_of({"bench", input, "--json", "--runs", "1"});
    const JsonValue& attributes = report["meshes"][0]["attributes"];
    ASSERT_FALSE(attributes.is_null());
    EXPECT_GT(attributes["pmc"]["attribute_bytes"].as_uint(), 0u);
    EXPECT_GT(attributes["pmc"]["bytes"].as_uint(), report["meshes"][0]["pmc"]["bytes"].as_uint());
    const JsonValue coarse =
        json_of({"bench", input, "--json", "--runs", "1", "--attribute-bits", "4"});
    EXPECT_LT(coarse["meshes"][0]["attributes"]["pmc"]["attribute_bytes"].as_uint(),
              attributes["pmc"]["attribute_bytes"].as_uint());
}

}  // namespace
}  // namespace pmc::test

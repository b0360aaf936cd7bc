// `pmc bench`: the added-edge entropy that prices polygon restoration for Draco, checked on
// meshes small enough to count by hand, and the real binary run on a small generated set.

#include "bench_measure.hpp"
#include "json_reader.hpp"
#include "polygon_edge_cost.hpp"
#include "temp_dir.hpp"

#include "pmc/codec/mesh.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace pmc::test {
namespace {

using cli::added_edge_flag_bytes;
using cli::boolean_sequence_entropy_bits;
using cli::fan_triangulation_edge_flags;

// A flat (nx x ny) grid of quads, vertex (i, j) at index j * (nx + 1) + i.
Mesh hand_quad_grid(std::uint32_t nx, std::uint32_t ny) {
    Mesh mesh;
    for (std::uint32_t j = 0; j <= ny; ++j) {
        for (std::uint32_t i = 0; i <= nx; ++i)
            mesh.positions.push_back({static_cast<double>(i), static_cast<double>(j), 0.0});
    }
    const auto at = [nx](std::uint32_t i, std::uint32_t j) { return j * (nx + 1) + i; };
    for (std::uint32_t j = 0; j < ny; ++j) {
        for (std::uint32_t i = 0; i < nx; ++i)
            mesh.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    }
    return mesh;
}

TEST(AddedEdgeEntropy, IsZeroForAConstantOrEmptySequence) {
    EXPECT_EQ(boolean_sequence_entropy_bits(0, 0), 0.0);
    EXPECT_EQ(boolean_sequence_entropy_bits(0, 10), 0.0);
    EXPECT_EQ(boolean_sequence_entropy_bits(10, 10), 0.0);
}

TEST(AddedEdgeEntropy, IsOneBitPerFlagWhenHalfAreSet) {
    EXPECT_DOUBLE_EQ(boolean_sequence_entropy_bits(1, 2), 2.0);
    EXPECT_DOUBLE_EQ(boolean_sequence_entropy_bits(50, 100), 100.0);
}

TEST(AddedEdgeEntropy, CountsTheDiagonalsOfATwoByTwoQuadGrid) {
    // 12 edges, 4 of them interior; each quad's fan adds one diagonal: 8 flags, 4 set, so 8 bits.
    const cli::AddedEdgeFlags flags = fan_triangulation_edge_flags(hand_quad_grid(2, 2));
    EXPECT_EQ(flags.interior_edges, 8u);
    EXPECT_EQ(flags.added_edges, 4u);
    EXPECT_EQ(added_edge_flag_bytes(flags), 1u);
}

TEST(AddedEdgeEntropy, MatchesTheClosedFormForTwoQuads) {
    // One shared edge, two diagonals: 3 flags, 2 set; H = -2 log2(2/3) - log2(1/3) = 3 log2 3 - 2.
    const cli::AddedEdgeFlags flags = fan_triangulation_edge_flags(hand_quad_grid(2, 1));
    EXPECT_EQ(flags.interior_edges, 3u);
    EXPECT_EQ(flags.added_edges, 2u);
    EXPECT_NEAR(boolean_sequence_entropy_bits(flags.added_edges, flags.interior_edges),
                3.0 * std::log2(3.0) - 2.0, 1e-12);
    EXPECT_EQ(added_edge_flag_bytes(flags), 1u);
}

TEST(AddedEdgeEntropy, CountsEveryFanDiagonalOfALargeFace) {
    // A lone hexagon: no interior edge of its own, 3 diagonals, all of them added: 0 bits.
    Mesh hexagon;
    for (int k = 0; k < 6; ++k)
        hexagon.positions.push_back({std::cos(k * 1.0), std::sin(k * 1.0), 0.0});
    hexagon.add_face({0, 1, 2, 3, 4, 5});
    const cli::AddedEdgeFlags flags = fan_triangulation_edge_flags(hexagon);
    EXPECT_EQ(flags.interior_edges, 3u);
    EXPECT_EQ(flags.added_edges, 3u);
    EXPECT_EQ(added_edge_flag_bytes(flags), 0u);
}

TEST(AddedEdgeEntropy, IsFreeForATriangleMesh) {
    Mesh tetrahedron;
    tetrahedron.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    tetrahedron.add_face({0, 2, 1});
    tetrahedron.add_face({0, 1, 3});
    tetrahedron.add_face({1, 2, 3});
    tetrahedron.add_face({2, 0, 3});
    const cli::AddedEdgeFlags flags = fan_triangulation_edge_flags(tetrahedron);
    EXPECT_EQ(flags.interior_edges, 6u);
    EXPECT_EQ(flags.added_edges, 0u);
    EXPECT_EQ(added_edge_flag_bytes(flags), 0u);
}

TEST(BenchMedian, TakesTheMiddleOrTheMeanOfTheMiddleTwo) {
    EXPECT_EQ(cli::median({}), 0.0);
    EXPECT_EQ(cli::median({3.0, 1.0, 2.0}), 2.0);
    EXPECT_EQ(cli::median({4.0, 1.0, 3.0, 2.0}), 2.5);
}

// --- The binary ------------------------------------------------------------------------------

struct BenchRun {
    int exit_code = -1;
    std::string out;
    std::string err;
};

std::string shell_quote(const std::string& text) {
    std::string quoted = "'";
    for (char c : text)
        quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

class PmcBench : public TempDirTest {
  protected:
    BenchRun pmc_bench(const std::vector<std::string>& args) {
        std::string command = shell_quote(PMC_BINARY_DIR "/cli/pmc") + " bench";
        for (const std::string& arg : args)
            command += " " + shell_quote(arg);
        command += " >" + shell_quote(temp_dir().file("stdout.txt").string()) + " 2>" +
                   shell_quote(temp_dir().file("stderr.txt").string());
        const int status = std::system(command.c_str());
        BenchRun run;
        run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        run.out = temp_dir().read_file("stdout.txt");
        run.err = temp_dir().read_file("stderr.txt");
        return run;
    }

    // meshes/quads.obj, meshes/sub/sphere.off, meshes/sub/wrong-index.off (a face names a vertex
    // the file does not have) and a file the scan must skip.
    std::string write_mesh_set() {
        const auto root = temp_dir().file("meshes");
        std::filesystem::create_directories(root / "sub");
        EXPECT_TRUE(io::write_mesh_file(io::synthetic::quad_torus(12, 8), root / "quads.obj").ok());
        EXPECT_TRUE(
            io::write_mesh_file(io::synthetic::triangle_sphere(2), root / "sub" / "sphere.off")
                .ok());
        temp_dir().write_file("meshes/sub/wrong-index.off",
                              "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
                              "3 0 1 2\n3 1 0 3\n3 0 1 7\n");
        temp_dir().write_file("meshes/notes.txt", "not a mesh\n");
        return root.string();
    }
};

JsonValue parse_or_fail(const std::string& text) {
    JsonParse parsed = parse_json(text);
    EXPECT_TRUE(parsed.value) << parsed.error << " in:\n" << text;
    return parsed.value ? std::move(*parsed.value) : JsonValue{};
}

TEST_F(PmcBench, ReportsOneRowPerMeshFileAndAnErrorForTheBadOne) {
    const BenchRun run = pmc_bench({write_mesh_set(), "--json", "--runs", "1", "--bits", "10"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const JsonValue report = parse_or_fail(run.out);
    const auto& meshes = report["meshes"].as_array();
    ASSERT_EQ(meshes.size(), 3u);
    EXPECT_EQ(meshes[0]["label"].as_string(), "quads.obj");
    EXPECT_EQ(meshes[1]["label"].as_string(), "sub/sphere.off");
    EXPECT_EQ(meshes[2]["label"].as_string(), "sub/wrong-index.off");
    EXPECT_TRUE(meshes[0]["error"].is_null());
    EXPECT_TRUE(meshes[1]["error"].is_null());
    ASSERT_FALSE(meshes[2]["error"].is_null());
    EXPECT_NE(meshes[2]["error"].as_string().find("read"), std::string::npos)
        << meshes[2]["error"].as_string();
}

TEST_F(PmcBench, MeasuresSizesAndPricesPolygonRestorationOnlyForPolygonMeshes) {
    const BenchRun run = pmc_bench({write_mesh_set(), "--json", "--runs", "1"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const JsonValue report = parse_or_fail(run.out);
    const JsonValue& quads = report["meshes"][0];
    const JsonValue& sphere = report["meshes"][1];
    for (const JsonValue* row : {&quads, &sphere}) {
        EXPECT_GT((*row)["pmc"]["bytes"].as_uint(), 0u);
        EXPECT_GT((*row)["pmc"]["lods"].as_uint(), 0u);
        ASSERT_EQ((*row)["draco"].as_array().size(), 2u);
        EXPECT_EQ((*row)["draco"][0]["level"].as_uint(), 7u);
        EXPECT_EQ((*row)["draco"][1]["level"].as_uint(), 10u);
        EXPECT_GT((*row)["draco"][1]["bytes"].as_uint(), 0u);
        EXPECT_GT((*row)["ratio"].as_double(), 0.0);
    }
    EXPECT_EQ(quads["face_degrees"]["4"].as_uint(), 96u);
    EXPECT_TRUE(quads["polygonal"].as_bool());
    EXPECT_GT(quads["polygon_restore"]["bytes"].as_uint(), 0u);
    EXPECT_EQ(quads["draco_polygons_bytes"].as_uint(),
              quads["draco"][1]["bytes"].as_uint() + quads["polygon_restore"]["bytes"].as_uint());
    EXPECT_FALSE(sphere["polygonal"].as_bool());
    EXPECT_EQ(sphere["polygon_restore"]["bytes"].as_uint(), 0u);
    EXPECT_EQ(sphere["draco_polygons_bytes"].as_uint(), sphere["draco"][1]["bytes"].as_uint());
}

// The bench also times each encode without the distortion measurement: the same stream but for
// the two distance codes (4 bytes) in every LOD's entry, and the summary relates the times.
TEST_F(PmcBench, TimesTheEncodeWithoutTheDistortionMeasurementToo) {
    const BenchRun run = pmc_bench({write_mesh_set(), "--json", "--runs", "1"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const JsonValue report = parse_or_fail(run.out);
    for (std::size_t i = 0; i < 2; ++i) {
        const JsonValue& pmc = report["meshes"][i]["pmc"];
        EXPECT_GT(pmc["encode_seconds_without_distortion"].as_double(), 0.0);
        EXPECT_GT(pmc["encode_cpu_seconds"].as_double(), 0.0);
        EXPECT_GT(pmc["encode_cpu_seconds_without_distortion"].as_double(), 0.0);
        EXPECT_EQ(pmc["bytes_without_distortion"].as_uint(),
                  pmc["bytes"].as_uint() - 4 * pmc["lods"].as_uint());
    }
    const JsonValue& cost = report["summary"]["distortion_cost"];
    ASSERT_TRUE(cost["median"].is_number());
    EXPECT_GT(cost["median"].as_double(), 0.0);
    EXPECT_GE(cost["max"].as_double(), cost["median"].as_double());
    const std::string worst = cost["max_mesh"].as_string();
    EXPECT_TRUE(worst == "quads.obj" || worst == "sub/sphere.off") << worst;
    const JsonValue& cpu = report["summary"]["distortion_cpu_cost"];
    ASSERT_TRUE(cpu["median"].is_number());
    EXPECT_GT(cpu["median"].as_double(), 0.0);
    EXPECT_GE(cpu["max"].as_double(), cpu["median"].as_double());
    const BenchRun text = pmc_bench({write_mesh_set(), "--runs", "1"});
    ASSERT_EQ(text.exit_code, 0) << text.err;
    EXPECT_NE(text.out.find("time with the distortion measurement / without: median"),
              std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("CPU time (all threads) with the distortion measurement / without:"),
              std::string::npos)
        << text.out;
}

TEST_F(PmcBench, SummarizesTheMedianRatiosOfTheMeasuredMeshes) {
    const BenchRun run = pmc_bench({write_mesh_set(), "--json", "--runs", "1"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const JsonValue report = parse_or_fail(run.out);
    const JsonValue& summary = report["summary"];
    EXPECT_EQ(summary["meshes"].as_uint(), 3u);
    EXPECT_EQ(summary["failed"].as_uint(), 1u);
    EXPECT_EQ(summary["all"]["meshes"].as_uint(), 2u);
    EXPECT_EQ(summary["polygon"]["meshes"].as_uint(), 1u);
    EXPECT_EQ(summary["triangle"]["meshes"].as_uint(), 1u);
    for (const char* mesh_class : {"all", "polygon", "triangle"})
        EXPECT_TRUE(summary[mesh_class]["median_ratio"].is_number()) << mesh_class;
    EXPECT_DOUBLE_EQ(summary["polygon"]["median_ratio"].as_double(),
                     report["meshes"][0]["ratio"].as_double());
}

TEST_F(PmcBench, PrintsATableWithTheErrorRowAndTheSummary) {
    const BenchRun run = pmc_bench({write_mesh_set(), "--runs", "1"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("quads.obj"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("4:96"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("sub/wrong-index.off"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("error: "), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("polygon meshes"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("triangle meshes"), std::string::npos) << run.out;
}

// A mesh that is not a 2-manifold (three faces on an edge): measured like any other, with
// what its restore LOD costs; --exact-positions adds the exact coordinates' share.
TEST_F(PmcBench, ReportsTheRestoreLodOfANonManifoldMesh) {
    const auto fins = temp_dir().write_file("fins.off",
                                            "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
                                            "3 0 1 2\n3 1 0 3\n3 0 1 4\n");
    const BenchRun run = pmc_bench({fins.string(), "--json", "--runs", "1"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const JsonValue report = parse_or_fail(run.out);
    const JsonValue& restore = report["meshes"][0]["pmc"]["restore"];
    EXPECT_GT(restore["bytes"].as_uint(), 0u);
    EXPECT_EQ(restore["cut_edges"].as_uint(), 1u);
    EXPECT_EQ(restore["stitched_vertices"].as_uint(), 4u);  // both ends, for two of the pages
    EXPECT_EQ(restore["exact_bytes"].as_uint(), 0u);

    const BenchRun exact = pmc_bench({fins.string(), "--json", "--runs", "1", "--exact-positions"});
    ASSERT_EQ(exact.exit_code, 0) << exact.err;
    const JsonValue exact_report = parse_or_fail(exact.out);
    const JsonValue& with_exact = exact_report["meshes"][0]["pmc"]["restore"];
    EXPECT_GT(with_exact["exact_bytes"].as_uint(), 0u);
    EXPECT_GT(with_exact["bytes"].as_uint(), restore["bytes"].as_uint());
}

TEST_F(PmcBench, FailsOnlyWhenNoMeshCanBeRead) {
    const auto garbage = temp_dir().write_file("garbage.off", "this is not OFF\n");
    const auto missing = temp_dir().file("missing.ply");
    const BenchRun run = pmc_bench({garbage.string(), missing.string(), "--json", "--runs", "1"});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find("could be read"), std::string::npos) << run.err;
    const JsonValue report = parse_or_fail(run.out);
    ASSERT_EQ(report["meshes"].as_array().size(), 2u);
    EXPECT_FALSE(report["meshes"][0]["error"].is_null());
    EXPECT_FALSE(report["meshes"][1]["error"].is_null());
    EXPECT_TRUE(report["summary"]["all"]["median_ratio"].is_null());
}

}  // namespace
}  // namespace pmc::test

// pmc bench's report of meshes with attributes (bench_report.hpp), on rows made by hand: the
// JSON "attributes" object, the median over the attribute-carrying meshes, and the text table
// that appears only when some mesh has attributes.

#include "bench_measure.hpp"
#include "bench_report.hpp"
#include "json_reader.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace pmc::test {
namespace {

using cli::BenchRow;

BenchRow measured_row(const std::string& label, std::uint64_t pmc_bytes,
                      std::uint64_t draco_bytes) {
    BenchRow row;
    row.label = label;
    row.path = label;
    row.read = true;
    row.vertices = 100;
    row.faces = 196;
    row.face_degrees[3] = 196;
    row.pmc.bytes = pmc_bytes;
    row.pmc.lods = 5;
    for (const int level : cli::k_bench_draco_levels)
        row.draco.push_back({level, draco_bytes, 0.001, 0.001});
    return row;
}

// With attributes: pmc's full stream of `pmc_bytes` (a quarter of it attributes) against Draco's
// `draco_bytes`, one of the two attributes not in Draco.
void add_attributes(BenchRow& row, std::uint64_t pmc_bytes, std::uint64_t draco_bytes) {
    cli::AttributeMeasure measure;
    measure.pmc.bytes = pmc_bytes;
    measure.pmc.stats.attribute_bytes = pmc_bytes / 4;
    measure.draco = {cli::k_bench_reference_draco_level, draco_bytes, 0.002, 0.002};
    storage::DracoAttributeUse colour;
    colour.name = "colour";
    colour.meaning = AttributeMeaning::colour;
    colour.draco_type = "COLOR";
    storage::DracoAttributeUse wide;
    wide.name = "spectrum";
    wide.in_baseline = storage::InBaseline::no;
    wide.reason = "200 components (a Draco attribute holds at most 127)";
    measure.in_draco = {colour, wide};
    row.attribute_count = 2;
    row.with_attributes = measure;
}

std::vector<BenchRow> rows() {
    std::vector<BenchRow> made = {
        measured_row("plain.off", 900, 1000), measured_row("a.ply", 800, 1000),
        measured_row("b.obj", 800, 1000), measured_row("c.ply", 800, 1000)};
    add_attributes(made[1], 1500, 2000);  // 0.75
    add_attributes(made[2], 1800, 2000);  // 0.9
    add_attributes(made[3], 2400, 2000);  // 1.2
    return made;
}

TEST(BenchAttributeReport, JsonCarriesEachMeshsAttributeFiguresAndTheirMedian) {
    const std::vector<BenchRow> made = rows();
    std::ostringstream out;
    cli::BenchOptions options;
    options.attributes.attribute_bits = 14;
    cli::write_bench_json(out, made, cli::summarize(made), options);
    const JsonParse parsed = parse_json(out.str());
    ASSERT_TRUE(parsed.value) << parsed.error;
    const JsonValue& report = *parsed.value;
    EXPECT_TRUE(report["meshes"][0]["attributes"].is_null());
    const JsonValue& a = report["meshes"][1]["attributes"];
    EXPECT_EQ(a["count"].as_uint(), 2u);
    EXPECT_EQ(a["pmc"]["bytes"].as_uint(), 1500u);
    EXPECT_EQ(a["pmc"]["attribute_bytes"].as_uint(), 375u);
    EXPECT_EQ(a["draco"]["bytes"].as_uint(), 2000u);
    EXPECT_EQ(a["draco"]["level"].as_uint(), 10u);
    EXPECT_EQ(a["draco_polygons_bytes"].as_uint(), 2000u);  // triangles: nothing to restore
    EXPECT_DOUBLE_EQ(a["ratio"].as_double(), 0.75);
    EXPECT_EQ(a["draco"]["in_draco"][0]["draco_type"].as_string(), "COLOR");
    EXPECT_FALSE(a["draco"]["in_draco"][1]["in_baseline"].as_bool());
    // The positions-only figures stay their own.
    EXPECT_DOUBLE_EQ(report["meshes"][1]["ratio"].as_double(), 0.8);
    const JsonValue& summary = report["summary"];
    EXPECT_EQ(summary["attributes"]["meshes"].as_uint(), 3u);
    EXPECT_DOUBLE_EQ(summary["attributes"]["median_ratio"].as_double(), 0.9);
    EXPECT_DOUBLE_EQ(summary["all"]["median_ratio"].as_double(), 0.8);
    EXPECT_EQ(summary["attribute_bits"].as_uint(), 14u);
    EXPECT_EQ(summary["normal_bits"].as_uint(), 10u);
    EXPECT_FALSE(summary["exact_attributes"].as_bool());
}

TEST(BenchAttributeReport, TextAddsATableAndAMedianLineOnlyForMeshesWithAttributes) {
    const std::vector<BenchRow> made = rows();
    std::ostringstream out;
    cli::write_bench_text(out, made, cli::summarize(made), cli::BenchOptions{});
    const std::string text = out.str();
    EXPECT_NE(text.find("meshes with attributes (float attributes 12 bits, normals 10 bits"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("spectrum: 200 components"), std::string::npos) << text;
    EXPECT_NE(text.find("attribute meshes  0.900  (3 meshes)"), std::string::npos) << text;

    const std::vector<BenchRow> plain = {made[0]};
    std::ostringstream plain_out;
    cli::write_bench_text(plain_out, plain, cli::summarize(plain), cli::BenchOptions{});
    EXPECT_EQ(plain_out.str().find("attribute"), std::string::npos) << plain_out.str();
}

}  // namespace
}  // namespace pmc::test

// `pmc bench --rd`: every LOD of the stream is measured and the budgets pick what fits. The
// chosen LOD is the finest whose prefix fits the bytes, the chosen rung the one of least RMS
// among those that fit, and the ratio theirs; the ladder ends with the full mesh; the full
// LOD lies within the quantization's reach of the input; one SVG is written per mesh.

#include "bench_rd.hpp"
#include "bench_rd_report.hpp"
#include "temp_dir.hpp"

#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace pmc::test {
namespace {

class BenchRd : public TempDirTest {
  protected:
    cli::RdRow measure(const Mesh& mesh, const char* name) {
        const auto path = temp_dir().file(name);
        EXPECT_TRUE(io::write_mesh_file(mesh, path).ok());
        cli::RdOptions options;
        options.bits = 10;
        options.samples = 5000;
        return cli::measure_rd(path, name, options);
    }
};

TEST_F(BenchRd, MeasuresEveryLodAndChoosesWhatFitsEachBudget) {
    const cli::RdRow row = measure(io::synthetic::bumpy_sphere(3, 5), "sphere.off");
    ASSERT_FALSE(row.error) << *row.error;
    ASSERT_GE(row.lods.size(), 3u);
    ASSERT_FALSE(row.ladder.empty());
    EXPECT_EQ(row.ladder.back().fraction, 1.0);
    EXPECT_EQ(row.ladder.back().vertices, row.vertices);
    // The full LOD is the input up to quantization: within half a step's diagonal of it (the
    // step is the box's longest side over 2^bits - 1; the figures are relative to the box's
    // diagonal, which is at least that side).
    EXPECT_LT(row.lods.back().surface.hausdorff, 0.5 * std::sqrt(3.0) / 1023);
    EXPECT_GT(row.lods.front().surface.rms, row.lods.back().surface.rms);
    ASSERT_EQ(row.budgets.size(), std::size(cli::k_rd_budgets));
    for (const cli::RdBudget& budget : row.budgets) {
        if (budget.lod) {
            EXPECT_LE(row.lods[*budget.lod].bytes, budget.bytes);
            if (*budget.lod + 1 < row.lods.size()) {
                EXPECT_GT(row.lods[*budget.lod + 1].bytes, budget.bytes);
            }
            EXPECT_EQ(budget.pmc_rms, row.lods[*budget.lod].surface.rms);
        }
        if (!budget.rung)
            continue;
        for (const cli::LadderRung& rung : row.ladder) {
            if (rung.bytes <= budget.bytes)
                EXPECT_LE(budget.rung_rms, rung.distance.rms);
        }
        ASSERT_TRUE(budget.ratio());
        if (budget.lod) {
            EXPECT_DOUBLE_EQ(*budget.ratio(), budget.pmc_rms / budget.rung_rms);
        } else {
            EXPECT_TRUE(std::isinf(*budget.ratio()));
        }
    }
    // The whole Draco file fits the 100% budget, and nothing fits none.
    EXPECT_TRUE(row.budgets.back().rung);
}

TEST_F(BenchRd, WritesAPlotAndAJsonRowPerMesh) {
    const cli::RdRow row = measure(io::synthetic::quad_torus(24, 16), "torus.obj");
    ASSERT_FALSE(row.error) << *row.error;
    std::ostringstream svg;
    cli::write_rd_svg(svg, row);
    EXPECT_EQ(svg.str().rfind("<svg", 0), 0u);
    EXPECT_NE(svg.str().find("polyline"), std::string::npos);
    EXPECT_NE(svg.str().find("</svg>"), std::string::npos);
    std::ostringstream json;
    cli::write_rd_json(json, {row}, {});
    EXPECT_NE(json.str().find("\"hausdorff\""), std::string::npos);
    EXPECT_NE(json.str().find("\"median_ratio\""), std::string::npos);
}

// The ladder's Draco files hold positions alone, so pmc's side of the comparison leaves the
// file's attributes out as well: the same LOD bytes as the bare mesh's, and the count said.
TEST_F(BenchRd, ComparesGeometryAloneOnAMeshWithAttributes) {
    for (const io::synthetic::NamedMesh& m : io::synthetic::attribute_meshes()) {
        if (m.name != "uv_seams")
            continue;
        const cli::RdRow with = measure(m.mesh, "uv.obj");
        ASSERT_FALSE(with.error) << *with.error;
        EXPECT_EQ(with.attributes_left_out, m.mesh.attributes.size());
        Mesh bare = m.mesh;
        bare.attributes.clear();
        bare.metadata.clear();
        const cli::RdRow without = measure(bare, "bare.obj");
        ASSERT_FALSE(without.error) << *without.error;
        EXPECT_EQ(without.attributes_left_out, 0u);
        ASSERT_EQ(with.lods.size(), without.lods.size());
        for (std::size_t k = 0; k < with.lods.size(); ++k)
            EXPECT_EQ(with.lods[k].bytes, without.lods[k].bytes) << k;
        std::ostringstream text;
        cli::write_rd_text(text, {with}, {});
        EXPECT_NE(text.str().find("attributes are left out (1 of the meshes"), std::string::npos)
            << text.str();
        return;
    }
    FAIL() << "no uv_seams mesh among the synthetic attribute meshes";
}

TEST_F(BenchRd, RecordsAnUnreadableFileAsAnError) {
    const auto path = temp_dir().write_file("broken.off", "OFF\n3 1 0\n0 0 0\n");
    const cli::RdRow row = cli::measure_rd(path, "broken.off", {});
    ASSERT_TRUE(row.error);
    EXPECT_NE(row.error->find("read"), std::string::npos);
}

// The ladder needs a 2-manifold (OpenMesh's halfedge mesh): a mesh that is not one gets an
// error naming why, not OpenMesh's complaints and an internal error.
TEST_F(BenchRd, SaysTheLadderNeedsASurfaceForAMeshThatIsNotOne) {
    const auto path = temp_dir().write_file("fins.off",
                                            "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
                                            "3 0 1 2\n3 1 0 3\n3 0 1 4\n");
    cli::RdOptions options;
    options.samples = 1000;
    const cli::RdRow row = cli::measure_rd(path, "fins.off", options);
    ASSERT_TRUE(row.error);
    EXPECT_NE(row.error->find("2-manifold surfaces only"), std::string::npos) << *row.error;
    EXPECT_EQ(row.error->find("internal"), std::string::npos) << *row.error;
}

}  // namespace
}  // namespace pmc::test

#pragma once
// The output of `pmc bench --rd`: a summary table (per mesh, pmc's RMS over the best rung's at
// each budget of k_rd_budgets; the median and the count of ratios <= 1 per budget), the same as
// JSON with every LOD and rung ({"meshes": [...], "summary": {...}}), and an SVG plot per mesh
// (log bytes against log RMS: pmc's LODs triangulated along the surface and as fans, and the
// ladder's rungs).

#include <filesystem>
#include <ostream>
#include <vector>

#include "bench_rd.hpp"

namespace pmc::cli {

void write_rd_text(std::ostream& out, const std::vector<RdRow>& rows, const RdOptions& options);
void write_rd_json(std::ostream& out, const std::vector<RdRow>& rows, const RdOptions& options);

// The plot of one row (no error) as an SVG document.
void write_rd_svg(std::ostream& out, const RdRow& row);

}  // namespace pmc::cli

#pragma once
// The output of `pmc bench`: the summary over all rows, an aligned text table, and the same
// fields as JSON ({"meshes": [...], "summary": {...}}). Field meanings (also printed under the
// text table):
//   bpv            bits per vertex of the input mesh
//   connectivity   entropy-coded cost of the face and edge symbols over all LOD chunks
//   geometry       entropy-coded cost of the position residuals (and refinement bits)
//   base           the stream header with its LOD table, plus the base mesh (the coarsest LOD,
//                  coded single-rate): 8 * (header_bytes + base_mesh_bytes) / vertices
//   total          8 * bytes / vertices; total - (connectivity + geometry + base) is what the
//                  range coder spends flushing each LOD chunk
//   draco+polygons Draco at level 10 plus the bytes that restore the polygons: the Shannon
//                  entropy of the fan triangulation's added-edge flags (polygon_edge_cost.hpp),
//                  0 for a triangle mesh
//   ratio          pmc bytes / draco+polygons bytes
// Meshes with attributes get a second table (and a JSON "attributes" object; null for a mesh
// without): pmc's full stream with its attributes (attr: their share of it) against Draco at
// level 10 with the same attributes at the same quantization, plus the polygons' bytes as above.
// The figures above are then those of the mesh without its attributes.

#include "bench_measure.hpp"

#include <cstddef>
#include <optional>
#include <ostream>
#include <vector>

namespace pmc::cli {

struct RatioMedian {
    std::size_t meshes = 0;       // rows without error in this class
    std::optional<double> ratio;  // their median ratio; empty when there are none
};

// A ratio of times across the measured meshes: its median, and the largest with its mesh.
struct TimeRatio {
    std::optional<double> median;  // empty when no mesh was measured
    double max = 0;
    std::string max_mesh;
};

struct BenchSummary {
    std::size_t meshes = 0;  // rows, failed ones included
    std::size_t failed = 0;
    RatioMedian all;
    RatioMedian polygon;     // some face of degree > 3
    RatioMedian triangle;    // triangles only
    RatioMedian attributes;  // meshes with attributes: pmc's full stream / Draco with them
    // pmc's encode time with the distortion measurement over its time without: wall-clock
    // time, and CPU time (all the process's threads: the measurement runs beside the
    // decimation, so it costs more CPU than time).
    TimeRatio distortion_cost, distortion_cpu_cost;
};

BenchSummary summarize(const std::vector<BenchRow>& rows);

void write_bench_text(std::ostream& out, const std::vector<BenchRow>& rows,
                      const BenchSummary& summary, const BenchOptions& options);

void write_bench_json(std::ostream& out, const std::vector<BenchRow>& rows,
                      const BenchSummary& summary, const BenchOptions& options);

// "3:120 4:800": the face-degree histogram in degree order.
std::string format_face_degrees(const BenchRow& row);

}  // namespace pmc::cli

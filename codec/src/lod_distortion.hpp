#pragma once
// The encoder's per-LOD distortion measurement (distance.hpp), run beside the decimation: each
// LOD is copied as the decoder will output it and measured against the input on the caller's
// Concurrency (concurrency.hpp) while the encoder makes the next LOD; without one, at once.
// One job runs at a time, in the order the LODs were added, and the last, started by
// finish(), measures the distances back to the input in parallel batches: the figures are
// those of a serial measurement, bit for bit.
// Memory: two copies of a LOD (the one measured, the next), besides the meter's.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "distortion.hpp"
#include "halfedge_mesh.hpp"
#include "pmc/codec/concurrency.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/triangulate.hpp"
#include "quantize.hpp"

namespace pmc::codec {

class LodDistortion {
  public:
    // `input`: the full-resolution surface, which must outlive this object (the first job
    // triangulates it). `concurrency` may be null.
    LodDistortion(const Mesh& input, std::uint32_t samples, Concurrency* concurrency);
    ~LodDistortion();  // waits for the job in flight
    LodDistortion(const LodDistortion&) = delete;
    LodDistortion& operator=(const LodDistortion&) = delete;

    // Queues the LOD `mesh` holds now, its vertices at their `grid` positions. Rethrows what an
    // earlier job threw (std::bad_alloc).
    void add(const HalfedgeMesh& mesh, const Grid& grid);

    // Starts the last job, which measures every queued LOD's distances back to the input; no
    // add() after it. The encoder calls it as soon as its last LOD is queued, so that the job
    // runs while it codes the stream.
    void finish();

    // Every queued LOD's distance to the input, in the order added (finish() first, if it
    // was not called); then the meter's memory is released.
    std::vector<SurfaceDistance> results();

  private:
    // Waits for the job in flight, then starts `task` (or runs it, without a concurrency).
    void run(std::function<void()> task);
    void join();

    const Mesh& m_input;
    std::uint32_t m_samples;
    Concurrency* m_concurrency;
    std::optional<DistortionMeter> m_meter;  // made by the first job
    bool m_finished = false;
    std::vector<SurfaceDistance> m_figures;  // the last job's
    Triangulator m_triangulator;             // the jobs'
    std::vector<std::uint32_t> m_triangles;  // the jobs'
    std::vector<Vec3d> m_positions;          // add()'s
    Mesh m_surfaces[2];                      // LOD k in m_surfaces[k % 2]
    int m_next = 0;
    std::unique_ptr<Concurrency::Job> m_job;  // last: destroyed (waited for) first
};

}  // namespace pmc::codec

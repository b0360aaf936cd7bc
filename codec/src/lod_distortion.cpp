#include "lod_distortion.hpp"

#include <cassert>
#include <utility>

namespace pmc::codec {

LodDistortion::LodDistortion(const Mesh& input, std::uint32_t samples, Concurrency* concurrency)
    : m_input(input), m_samples(samples), m_concurrency(concurrency) {}

LodDistortion::~LodDistortion() {
    m_job.reset();  // the job's destructor waits for it; the members it uses are still alive
}

void LodDistortion::join() {
    if (m_job) {
        const std::unique_ptr<Concurrency::Job> job = std::move(m_job);
        job->join();
    }
}

void LodDistortion::run(std::function<void()> task) {
    join();
    if (m_concurrency == nullptr) {
        task();
        return;
    }
    m_job = m_concurrency->start(std::move(task));
}

void LodDistortion::add(const HalfedgeMesh& mesh, const Grid& grid) {
    assert(!m_finished);
    // The job in flight reads the other surface; the one before it, which used this one, has
    // been waited for by the last add().
    Mesh& surface = m_surfaces[m_next];
    m_next ^= 1;
    m_positions.resize(mesh.vertex_slots());
    for (Index v = 0; v < mesh.vertex_slots(); ++v)
        m_positions[v] = grid.position(mesh.position(v));
    mesh.to_mesh(m_positions, surface);
    run([this, &surface] {
        if (!m_meter)
            m_meter.emplace(triangulate(m_input, Triangulation::surface), m_samples, m_concurrency);
        m_triangulator.run(surface, Triangulation::surface, m_triangles);
        m_meter->add(surface.positions, m_triangles);
    });
}

void LodDistortion::finish() {
    assert(!m_finished);
    m_finished = true;
    run([this] {
        if (m_meter) {
            m_figures = m_meter->results();
            m_meter.reset();
        }
    });
}

std::vector<SurfaceDistance> LodDistortion::results() {
    if (!m_finished)
        finish();
    join();
    return std::move(m_figures);
}

}  // namespace pmc::codec

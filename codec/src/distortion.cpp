#include "distortion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bounding_box.hpp"
#include "unit_scale.hpp"

namespace pmc::codec {
namespace {

// splitmix64: a fixed seed, so the same meshes always give the same samples.
class SampleRandom {
  public:
    double uniform() {  // in [0, 1)
        std::uint64_t z = (m_state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        return static_cast<double>(z >> 11) * 0x1.0p-53;
    }

  private:
    std::uint64_t m_state = 0x5eed5eed5eed5eedull;
};

double triangle_area(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const Vec3d w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3d n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

// At most `count` of the vertices the triangles use, spread evenly over their numbering.
void sample_corners(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles,
                    std::uint32_t count, std::vector<Vec3d>& corners) {
    corners.clear();
    std::vector<std::uint8_t> used(points.size(), 0);
    std::size_t used_count = 0;
    for (const std::uint32_t v : triangles) {
        used_count += used[v] == 0;
        used[v] = 1;
    }
    const std::size_t stride = std::max<std::size_t>(1, (used_count + count - 1) / count);
    std::size_t seen = 0;
    for (std::size_t v = 0; v < points.size(); ++v) {
        if (used[v] && seen++ % stride == 0)
            corners.push_back(points[v]);
    }
}

// A LOD's hierarchy answers only the reference's samples (2,500 by default) before the next LOD
// replaces it, so its build, not its queries, is the cost: leaves of 16 triangles build in
// two thirds of the time of 4's and answer those queries about as fast. The reference's
// hierarchy answers every LOD's samples and keeps the default leaves.
constexpr std::uint32_t k_candidate_leaf_triangles = 16;

// Queries per batch when they run in parallel: enough to amortize a batch's start (its first
// query starts from no nearby hint), small enough that 2,500 samples make several batches.
constexpr std::size_t k_query_batch = 512;

// Vertices checked for the maximum besides the area samples: the maximum is often at a corner
// (a cut-off tip, a moved vertex), and a quarter of the area samples' cost finds most of them.
std::uint32_t corner_samples(std::uint32_t area_samples) {
    return std::max<std::uint32_t>(1, area_samples / 4);
}

double bounding_diagonal(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles) {
    if (triangles.empty())
        return 0;
    BoundingBox box = BoundingBox::around(points[triangles[0]]);
    for (const std::uint32_t v : triangles)
        box.extend(points[v]);
    const Vec3d d{box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]};
    return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

}  // namespace

void sample_surface(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles,
                    std::uint32_t count, std::vector<Vec3d>& samples) {
    samples.clear();
    const std::size_t n = triangles.size() / 3;
    double total = 0;
    for (std::size_t t = 0; t < n; ++t) {
        total += triangle_area(points[triangles[3 * t]], points[triangles[3 * t + 1]],
                               points[triangles[3 * t + 2]]);
    }
    if (!(total > 0)) {
        for (const std::uint32_t v : triangles)
            samples.push_back(points[v]);
        return;
    }
    SampleRandom random;
    samples.reserve(count);
    // Sample i falls at (i + jitter) / count of the running area: every triangle gets its share.
    std::size_t t = 0;
    double running =
        triangle_area(points[triangles[0]], points[triangles[1]], points[triangles[2]]);
    for (std::uint32_t i = 0; i < count; ++i) {
        const double target = (i + random.uniform()) / count * total;
        while (running < target && t + 1 < n) {
            ++t;
            running += triangle_area(points[triangles[3 * t]], points[triangles[3 * t + 1]],
                                     points[triangles[3 * t + 2]]);
        }
        const Vec3d& a = points[triangles[3 * t]];
        const Vec3d& b = points[triangles[3 * t + 1]];
        const Vec3d& c = points[triangles[3 * t + 2]];
        const double s = std::sqrt(random.uniform()), r = random.uniform();
        const double wa = 1 - s, wb = s * (1 - r), wc = s * r;
        samples.push_back({wa * a[0] + wb * b[0] + wc * c[0], wa * a[1] + wb * b[1] + wc * c[1],
                           wa * a[2] + wb * b[2] + wc * c[2]});
    }
}

std::span<const Vec3d> DistortionMeter::scaled(std::span<const Vec3d> points) {
    if (m_scale == 1)
        return points;
    m_scaled.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        for (int k = 0; k < 3; ++k)
            m_scaled[i][k] = points[i][k] * m_scale;
    }
    return m_scaled;
}

DistortionMeter::DistortionMeter(std::span<const Vec3d> points,
                                 std::span<const std::uint32_t> triangles, std::uint32_t samples,
                                 Concurrency* concurrency)
    : DistortionMeter(Mesh{std::vector<Vec3d>(points.begin(), points.end()),
                           {},
                           std::vector<std::uint32_t>(triangles.begin(), triangles.end())},
                      samples, concurrency) {}

DistortionMeter::DistortionMeter(Mesh&& triangulated, std::uint32_t samples,
                                 Concurrency* concurrency)
    : m_samples(std::max<std::uint32_t>(samples, 1)),
      m_concurrency(concurrency),
      m_scale(unit_scale(largest_magnitude(triangulated.positions, triangulated.face_indices))),
      m_reference_empty(triangulated.face_indices.empty()),
      m_reference_points(std::move(triangulated.positions)),
      m_reference_triangles(std::move(triangulated.face_indices)) {
    if (m_scale != 1) {
        for (Vec3d& p : m_reference_points) {
            for (double& c : p)
                c *= m_scale;
        }
    }
    const std::span<const Vec3d> points(m_reference_points);
    const std::span<const std::uint32_t> triangles(m_reference_triangles);
    m_diagonal = bounding_diagonal(points, triangles);
    sample_surface(points, triangles, m_samples, m_reference_samples);
    sample_corners(points, triangles, corner_samples(m_samples), m_reference_corners);
    sort_spatially(m_reference_samples);
    sort_spatially(m_reference_corners);
}

DistortionMeter::OneSided DistortionMeter::summarize(std::span<const double> area_squared,
                                                     std::span<const double> corner_squared) {
    OneSided out;
    double sum = 0;
    for (const double d : area_squared) {
        sum += d;
        out.max = std::max(out.max, d);
    }
    for (const double d : corner_squared)
        out.max = std::max(out.max, d);
    out.rms = area_squared.empty() ? 0 : std::sqrt(sum / static_cast<double>(area_squared.size()));
    out.max = std::sqrt(out.max);
    return out;
}

void DistortionMeter::query(const TriangleBvh& target, std::span<const Vec3d> points,
                            std::span<const std::uint32_t> order, std::span<double> squared) {
    // Points in spatial order (sort_spatially(), spatial_order()): each query starts from the
    // last one's nearest triangle (triangle_bvh.hpp). A batch starts afresh, and every answer
    // is the exact nearest distance, so how the points are batched changes no figure.
    const auto batch = [&](std::size_t b) {
        const std::size_t end = std::min(squared.size(), (b + 1) * k_query_batch);
        std::uint32_t hint = 0;
        for (std::size_t i = b * k_query_batch; i < end; ++i)
            squared[i] = target.nearest_squared(points[order.empty() ? i : order[i]], hint);
    };
    const std::size_t batches = (squared.size() + k_query_batch - 1) / k_query_batch;
    if (m_concurrency != nullptr && batches > 1) {
        m_concurrency->for_each(batches, batch);
        return;
    }
    for (std::size_t b = 0; b < batches; ++b)
        batch(b);
}

DistortionMeter::OneSided DistortionMeter::one_sided(const TriangleBvh& target,
                                                     std::span<const Vec3d> area_samples,
                                                     std::span<const Vec3d> corner_samples) {
    m_squared.resize(area_samples.size() + corner_samples.size());
    const std::span<double> squared(m_squared);
    query(target, area_samples, {}, squared.first(area_samples.size()));
    query(target, corner_samples, {}, squared.subspan(area_samples.size()));
    return summarize(squared.first(area_samples.size()), squared.subspan(area_samples.size()));
}

void DistortionMeter::add(std::span<const Vec3d> input_points,
                          std::span<const std::uint32_t> triangles) {
    Queued queued;
    queued.begin = queued.corners = queued.end = m_queued_samples.size();
    if (m_reference_empty || !(m_diagonal > 0) || triangles.empty()) {
        queued.infinite = !m_reference_empty && m_diagonal > 0;
        m_queued.push_back(queued);
        return;
    }
    const std::span<const Vec3d> points = scaled(input_points);
    m_candidate.build(points, triangles, k_candidate_leaf_triangles);
    sample_surface(points, triangles, m_samples, m_candidate_samples);
    sample_corners(points, triangles, corner_samples(m_samples), m_candidate_corners);
    sort_spatially(m_candidate_samples);
    sort_spatially(m_candidate_corners);
    queued.forward = one_sided(m_candidate, m_reference_samples, m_reference_corners);
    m_queued_samples.insert(m_queued_samples.end(), m_candidate_samples.begin(),
                            m_candidate_samples.end());
    queued.corners = m_queued_samples.size();
    m_queued_samples.insert(m_queued_samples.end(), m_candidate_corners.begin(),
                            m_candidate_corners.end());
    queued.end = m_queued_samples.size();
    m_queued.push_back(queued);
}

std::vector<SurfaceDistance> DistortionMeter::results() {
    if (m_reference.empty() && !m_reference_empty) {
        // The LODs' hierarchy is no longer needed: the reference's takes its memory.
        std::swap(m_reference, m_candidate);
        m_reference.build(m_reference_points, m_reference_triangles);
        std::vector<Vec3d>().swap(m_reference_points);
        std::vector<std::uint32_t>().swap(m_reference_triangles);
    }
    // Every queued sample's squared distance to the reference, queried in spatial order.
    const std::vector<std::uint32_t> order = spatial_order(m_queued_samples);
    std::vector<double> in_order(m_queued_samples.size());
    query(m_reference, m_queued_samples, order, in_order);
    std::vector<double> squared(m_queued_samples.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        squared[order[i]] = in_order[i];
    std::vector<SurfaceDistance> out;
    out.reserve(m_queued.size());
    for (const Queued& q : m_queued) {
        if (q.infinite) {
            const double inf = std::numeric_limits<double>::infinity();
            out.push_back({inf, inf});
            continue;
        }
        if (q.begin == q.end) {  // no reference surface: nothing to measure against
            out.push_back({});
            continue;
        }
        // Summed in each surface's own sample order, so the figures are those of a pass over
        // that surface alone.
        const std::span<const double> all(squared);
        const OneSided backward = summarize(all.subspan(q.begin, q.corners - q.begin),
                                            all.subspan(q.corners, q.end - q.corners));
        out.push_back({std::max(q.forward.rms, backward.rms) / m_diagonal,
                       std::max(q.forward.max, backward.max) / m_diagonal});
    }
    m_queued.clear();
    m_queued_samples.clear();
    return out;
}

SurfaceDistance DistortionMeter::measure(std::span<const Vec3d> points,
                                         std::span<const std::uint32_t> triangles) {
    add(points, triangles);
    return results().back();
}

SurfaceDistance surface_distance(const Mesh& reference, const Mesh& other,
                                 const DistanceOptions& options) {
    DistortionMeter meter(triangulate(reference, options.triangulation), options.samples);
    const Mesh b = triangulate(other, options.triangulation);
    return meter.measure(b.positions, b.face_indices);
}

}  // namespace pmc::codec

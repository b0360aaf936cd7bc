#pragma once
// The distortion meter behind surface_distance() (distance.hpp), shaped for the encoder, which
// measures every LOD against one reference: the reference's samples are made once, each LOD's
// hierarchy as it is added. The distances from the LODs' samples back to the reference are
// measured together, at results(): in one pass over the samples of every LOD in spatial order,
// each query finds the reference's triangles near it still in cache from the one before, where
// a pass per LOD, with samples far apart, finds none. The reference's hierarchy is built only
// then, in the memory the LODs' hierarchies used: the two largest hierarchies (the reference's
// and the full-resolution LOD's, alike in size) never take memory at the same time.

#include <cstdint>
#include <span>
#include <vector>

#include "pmc/codec/concurrency.hpp"
#include "pmc/codec/distance.hpp"
#include "triangle_bvh.hpp"

namespace pmc::codec {

// `count` points on the triangles, in proportion to their area (stratified over the running sum
// of areas, jittered from a fixed seed). All triangle corners when the total area is zero.
void sample_surface(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles,
                    std::uint32_t count, std::vector<Vec3d>& samples);

// Relative distances do not depend on the meshes' scale; a meter whose reference has
// coordinates beyond 2^200 (or all below 2^-200) measures both surfaces multiplied by the
// power of two that brings them near 1 (unit_scale.hpp), so such meshes get the figures
// they would at scale 1 instead of overflowing or vanishing ones.
class DistortionMeter {
  public:
    // `triangles`: 3 indices into `points` per triangle. `samples`: area samples per surface.
    // With `concurrency`, the queries run on it in batches (the figures are the same).
    DistortionMeter(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles,
                    std::uint32_t samples, Concurrency* concurrency = nullptr);
    // The same, keeping `triangulated`'s buffers (a mesh of triangles only) instead of copies.
    DistortionMeter(Mesh&& triangulated, std::uint32_t samples, Concurrency* concurrency = nullptr);

    // Queues the symmetric distance from the reference to these triangles (distance.hpp): the
    // reference's samples are measured against them now (their hierarchy is not kept), their
    // own samples are kept for results(): memory O(samples) per surface queued.
    void add(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles);

    // The distances of the surfaces add() queued since the last call, in the order added. The
    // figures do not depend on how many were queued together.
    std::vector<SurfaceDistance> results();

    // One surface's distance: add(), then results().
    SurfaceDistance measure(std::span<const Vec3d> points,
                            std::span<const std::uint32_t> triangles);

  private:
    struct OneSided {
        double rms = 0, max = 0;
    };
    // RMS over the area samples' squared distances, maximum over those and the corners'.
    static OneSided summarize(std::span<const double> area_squared,
                              std::span<const double> corner_squared);
    // The distances from these samples to `target`.
    OneSided one_sided(const TriangleBvh& target, std::span<const Vec3d> area_samples,
                       std::span<const Vec3d> corner_samples);
    // squared[i] = the squared distance from points[order[i]] to `target` (order empty: i),
    // the points queried in that order, in batches on m_concurrency when there is one.
    void query(const TriangleBvh& target, std::span<const Vec3d> points,
               std::span<const std::uint32_t> order, std::span<double> squared);
    // A queued surface: its samples are m_queued_samples[begin, corners) (area samples, in
    // spatial order) and [corners, end) (vertices, for the maximum).
    struct Queued {
        OneSided forward;
        std::size_t begin = 0, corners = 0, end = 0;
        bool infinite = false;  // no triangles: infinitely far
    };

    // `points` times m_scale, in m_scaled, or `points` when m_scale is 1.
    std::span<const Vec3d> scaled(std::span<const Vec3d> points);

    std::uint32_t m_samples;
    Concurrency* m_concurrency;
    double m_scale = 1;  // a power of two
    std::vector<Vec3d> m_scaled;
    double m_diagonal = 0;
    bool m_reference_empty = true;
    // The reference's points (times m_scale) and triangles, until results() builds m_reference.
    std::vector<Vec3d> m_reference_points;
    std::vector<std::uint32_t> m_reference_triangles;
    TriangleBvh m_reference;
    std::vector<Vec3d> m_reference_samples, m_reference_corners;
    TriangleBvh m_candidate;
    std::vector<Vec3d> m_candidate_samples, m_candidate_corners;
    std::vector<Queued> m_queued;
    std::vector<Vec3d> m_queued_samples;
    std::vector<double> m_squared;  // one_sided()'s distances
};

}  // namespace pmc::codec

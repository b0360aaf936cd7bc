#pragma once
// The distortion meter behind surface_distance() (distance.hpp), shaped for the encoder, which
// measures every LOD against one reference: the reference's hierarchy and samples are made
// once, each LOD's as it is measured.

#include <cstdint>
#include <span>
#include <vector>

#include "pmc/codec/distance.hpp"
#include "triangle_bvh.hpp"

namespace pmc::codec {

// `count` points on the triangles, in proportion to their area (stratified over the running sum
// of areas, jittered from a fixed seed). All triangle corners when the total area is zero.
void sample_surface(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles,
                    std::uint32_t count, std::vector<Vec3d>& samples);

class DistortionMeter {
  public:
    // `triangles`: 3 indices into `points` per triangle. `samples`: area samples per surface.
    DistortionMeter(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles,
                    std::uint32_t samples);

    // The symmetric distance from the reference to these triangles (distance.hpp).
    SurfaceDistance measure(std::span<const Vec3d> points,
                            std::span<const std::uint32_t> triangles);

  private:
    struct OneSided {
        double rms = 0, max = 0;
    };
    static OneSided one_sided(const TriangleBvh& target, std::span<const Vec3d> area_samples,
                              std::span<const Vec3d> corner_samples);

    std::uint32_t m_samples;
    double m_diagonal = 0;
    bool m_reference_empty = true;
    TriangleBvh m_reference;
    std::vector<Vec3d> m_reference_samples, m_reference_corners;
    TriangleBvh m_candidate;
    std::vector<Vec3d> m_candidate_samples, m_candidate_corners;
};

}  // namespace pmc::codec

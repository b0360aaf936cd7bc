#pragma once
// A bounding-volume hierarchy over a triangle soup, for nearest-surface queries (the distortion
// measurement, distortion.hpp). Built in O(n) after an O(n) radix sort of the triangles by the
// Morton code of their centroids: each node splits its range where the highest differing code
// bit changes, so nodes are compact in space. Queries descend nearer child first and prune by
// box distance; the answer is exact (the smallest distance to any triangle), only the work
// depends on the tree's shape.

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "bounding_box.hpp"
#include "large_array.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::codec {

class TriangleBvh {
  public:
    // `triangles` holds 3 indices into `points` per triangle; a leaf holds up to
    // `leaf_triangles` of them (fewer nodes: a cheaper build, queries that test more
    // triangles). Replaces any earlier content; the buffers are reused.
    void build(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles,
               std::uint32_t leaf_triangles = 4);

    bool empty() const { return m_triangles.empty(); }

    // The squared distance from `p` to the nearest triangle, or `bound` when none is nearer
    // than sqrt(bound) (infinity when the hierarchy is empty).
    double nearest_squared(const Vec3d& p,
                           double bound = std::numeric_limits<double>::infinity()) const;

    // The same, starting from the distance to triangle `hint` (a position in leaf order, as
    // the last answer gave it; any value is valid): points queried in spatial order prune
    // most of the tree at once when each starts from its predecessor's nearest triangle.
    // `hint` becomes the nearest triangle's position.
    double nearest_squared(const Vec3d& p, std::uint32_t& hint) const;

  private:
    struct Triangle {
        Vec3d a, ab, ac;  // a vertex and the two edges from it
    };
    // An inner node holds its two children's boxes, so that a query reads one cache line per
    // node it opens. The boxes are floats relative to m_origin, rounded outwards (and widened
    // by m_slack, which covers the rounding of a query point's own offset from m_origin): they
    // hold the double boxes, so pruning by them stays exact, at half the memory.
    struct alignas(64) Node {
        float lo[2][3], hi[2][3];
        std::uint32_t child[2];  // leaf: first triangle; inner: node index
        std::uint32_t count[2];  // leaf: triangles (> 0); inner: 0
    };
    struct ChildBox {  // a child being built, its box in doubles; empty by default
        Vec3d lo{1, 1, 1}, hi{0, 0, 0};
        std::uint32_t index = 0, count = 0;
    };
    void set_frame(const BoundingBox& extent);
    ChildBox leaf_box(std::uint32_t begin, std::uint32_t end) const;
    void set_child(Node& node, int side, const ChildBox& child) const;
    ChildBox build_node(std::uint32_t begin, std::uint32_t end, int bit);
    double search(const Vec3d& p, double best, std::uint32_t* nearest) const;

    // Large arrays (large_array.hpp): a 1M-face mesh's hierarchy is hundreds of megabytes.
    LargeVector<Triangle> m_triangles;  // in leaf order
    LargeVector<Node> m_nodes;          // depth first, the root at 0
    std::uint32_t m_leaf_triangles = 4;
    Vec3d m_origin{0, 0, 0};
    double m_slack = 0;
    LargeVector<std::uint32_t> m_codes;
    LargeVector<std::uint32_t> m_order, m_scratch;
};

// The point of the triangle (a, a + ab, a + ac) nearest to p, degenerate triangles included.
Vec3d closest_point_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& ab, const Vec3d& ac);

// The points' indices along a Morton curve over their bounding box (ties in index order), so
// that queries made in that order (with nearest_squared()'s hint) stay near each other in the
// tree and in memory.
std::vector<std::uint32_t> spatial_order(std::span<const Vec3d> points);

// Reorders points into their spatial_order().
void sort_spatially(std::vector<Vec3d>& points);

// The squared distance from p to that point.
double point_triangle_squared(const Vec3d& p, const Vec3d& a, const Vec3d& ab, const Vec3d& ac);

}  // namespace pmc::codec

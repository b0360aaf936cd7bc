#include "triangle_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bounding_box.hpp"

namespace pmc::codec {
namespace {

constexpr int k_morton_bits_per_axis = 10;

double dot(const Vec3d& a, const Vec3d& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3d minus(const Vec3d& a, const Vec3d& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

Vec3d along(const Vec3d& a, const Vec3d& ab, double t) {
    return {a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]};
}

Vec3d closest_on_segment(const Vec3d& p, const Vec3d& a, const Vec3d& ab) {
    const double len = dot(ab, ab);
    const double t = len > 0 ? dot(minus(p, a), ab) / len : 0.0;
    return along(a, ab, std::clamp(t, 0.0, 1.0));
}

double squared_distance(const Vec3d& a, const Vec3d& b) {
    const Vec3d d = minus(a, b);
    return dot(d, d);
}

// Spreads the low 10 bits of x to every third bit.
std::uint32_t spread_bits(std::uint32_t x) {
    x &= 0x3ffu;
    x = (x | (x << 16)) & 0x030000ffu;
    x = (x | (x << 8)) & 0x0300f00fu;
    x = (x | (x << 4)) & 0x030c30c3u;
    x = (x | (x << 2)) & 0x09249249u;
    return x;
}

// The Morton code of p on a grid of 2^k_morton_bits_per_axis cells an axis over `box`.
std::uint32_t morton_code(const Vec3d& p, const BoundingBox& box) {
    const double cells = double(1u << k_morton_bits_per_axis);
    std::uint32_t code = 0;
    for (int k = 0; k < 3; ++k) {
        const double extent = box.hi[k] - box.lo[k];
        const double u = extent > 0 ? (p[k] - box.lo[k]) / extent * cells : 0.0;
        code |= spread_bits(static_cast<std::uint32_t>(std::clamp(u, 0.0, cells - 1))) << (2 - k);
    }
    return code;
}

double box_squared(const Vec3d& p, const float (&lo)[3], const float (&hi)[3]) {
    double d = 0;
    for (int k = 0; k < 3; ++k) {
        const double below = lo[k] - p[k], above = p[k] - hi[k];
        const double gap = below > 0 ? below : (above > 0 ? above : 0.0);
        d += gap * gap;
    }
    return d;
}

// The largest float not above x, and the smallest not below it (the infinities beyond the
// float range, NaN for NaN): the hierarchy's boxes in float hold the boxes they round.
float float_at_most(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) > x)
        f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
}
float float_at_least(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) < x)
        f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
}

}  // namespace

Vec3d closest_point_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& ab, const Vec3d& ac) {
    // Which feature of the triangle (vertex, edge or face) is nearest, from the signs of the
    // projections of p onto the edges (the Voronoi regions of the triangle's features).
    const Vec3d ap = minus(p, a);
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0)
        return a;
    const Vec3d b = along(a, ab, 1.0);
    const Vec3d bp = minus(ap, ab);
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3)
        return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0)
        return along(a, ab, d1 / (d1 - d3));
    const Vec3d c = along(a, ac, 1.0);
    const Vec3d cp = minus(ap, ac);
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6)
        return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0)
        return along(a, ac, d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    const Vec3d bc = minus(ac, ab);
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0)
        return along(b, bc, (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double sum = va + vb + vc;
    if (!(sum > 0)) {  // degenerate: the nearest point of its three edges
        const Vec3d candidates[3] = {closest_on_segment(p, a, ab), closest_on_segment(p, a, ac),
                                     closest_on_segment(p, b, bc)};
        const Vec3d* best = &candidates[0];
        for (const Vec3d& q : candidates) {
            if (squared_distance(p, q) < squared_distance(p, *best))
                best = &q;
        }
        return *best;
    }
    const double v = vb / sum, w = vc / sum;
    return {a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w,
            a[2] + ab[2] * v + ac[2] * w};
}

double point_triangle_squared(const Vec3d& p, const Vec3d& a, const Vec3d& ab, const Vec3d& ac) {
    return squared_distance(p, closest_point_on_triangle(p, a, ab, ac));
}

std::vector<std::uint32_t> spatial_order(std::span<const Vec3d> points) {
    std::vector<std::uint32_t> order(points.size());
    if (points.empty())
        return order;
    const BoundingBox box = bounding_box(points);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        keyed[i] = {morton_code(points[i], box), static_cast<std::uint32_t>(i)};
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t i = 0; i < keyed.size(); ++i)
        order[i] = keyed[i].second;
    return order;
}

void sort_spatially(std::vector<Vec3d>& points) {
    if (points.size() < 2)
        return;
    std::vector<Vec3d> sorted;
    sorted.reserve(points.size());
    for (const std::uint32_t i : spatial_order(points))
        sorted.push_back(points[i]);
    points.swap(sorted);
}

void TriangleBvh::build(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles,
                        std::uint32_t leaf_triangles) {
    m_leaf_triangles = std::max<std::uint32_t>(leaf_triangles, 1);
    const std::size_t n = triangles.size() / 3;
    m_triangles.clear();
    m_nodes.clear();
    if (n == 0)
        return;
    // Morton codes of the centroids over the centroids' box.
    const auto centroid = [&](std::size_t t) {
        const Vec3d& a = points[triangles[3 * t]];
        const Vec3d& b = points[triangles[3 * t + 1]];
        const Vec3d& c = points[triangles[3 * t + 2]];
        return Vec3d{(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0,
                     (a[2] + b[2] + c[2]) / 3.0};
    };
    BoundingBox box = BoundingBox::around(centroid(0));
    for (std::size_t t = 1; t < n; ++t)
        box.extend(centroid(t));
    m_codes.resize(n);
    for (std::size_t t = 0; t < n; ++t)
        m_codes[t] = morton_code(centroid(t), box);
    // LSD radix sort of the triangle indices by code, 10 bits a pass.
    m_order.resize(n);
    m_scratch.resize(n);
    for (std::size_t t = 0; t < n; ++t)
        m_order[t] = static_cast<std::uint32_t>(t);
    for (int shift = 0; shift < 3 * k_morton_bits_per_axis; shift += 10) {
        std::vector<std::uint32_t> count(1025, 0);
        for (const std::uint32_t t : m_order)
            ++count[((m_codes[t] >> shift) & 0x3ffu) + 1];
        for (std::size_t b = 1; b < count.size(); ++b)
            count[b] += count[b - 1];
        for (const std::uint32_t t : m_order)
            m_scratch[count[(m_codes[t] >> shift) & 0x3ffu]++] = t;
        std::swap(m_order, m_scratch);
    }
    m_triangles.resize(n);
    BoundingBox extent = BoundingBox::around(points[triangles[0]]);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t t = m_order[i];
        const Vec3d& a = points[triangles[3 * t]];
        m_triangles[i] = {a, minus(points[triangles[3 * t + 1]], a),
                          minus(points[triangles[3 * t + 2]], a)};
        m_scratch[i] = m_codes[t];
        for (int c = 0; c < 3; ++c)
            extent.extend(points[triangles[3 * t + c]]);
    }
    std::swap(m_codes, m_scratch);  // codes in sorted order, for the splits
    set_frame(extent);
    m_nodes.reserve(n / m_leaf_triangles + 2);
    if (n <= m_leaf_triangles) {
        m_nodes.push_back({});
        set_child(m_nodes[0], 0, leaf_box(0, static_cast<std::uint32_t>(n)));
        set_child(m_nodes[0], 1, ChildBox{});  // empty: no point is ever near it
        return;
    }
    build_node(0, static_cast<std::uint32_t>(n), 3 * k_morton_bits_per_axis - 1);
}

void TriangleBvh::set_frame(const BoundingBox& extent) {
    double size = 0;
    for (int k = 0; k < 3; ++k) {
        m_origin[k] = 0.5 * (extent.lo[k] + extent.hi[k]);
        size = std::max(size, extent.hi[k] - extent.lo[k]);
    }
    if (!std::isfinite(m_origin[0]) || !std::isfinite(m_origin[1]) || !std::isfinite(m_origin[2]) ||
        !std::isfinite(size)) {
        m_origin = {0, 0, 0};
        size = 0;
    }
    m_slack = size * 0x1p-30;
}

TriangleBvh::ChildBox TriangleBvh::leaf_box(std::uint32_t begin, std::uint32_t end) const {
    ChildBox leaf;
    leaf.index = begin;
    leaf.count = end - begin;
    leaf.lo = leaf.hi = m_triangles[begin].a;
    for (std::uint32_t t = begin; t < end; ++t) {
        const Triangle& tri = m_triangles[t];
        for (int k = 0; k < 3; ++k) {
            for (const double c : {tri.a[k], tri.a[k] + tri.ab[k], tri.a[k] + tri.ac[k]}) {
                leaf.lo[k] = std::min(leaf.lo[k], c);
                leaf.hi[k] = std::max(leaf.hi[k], c);
            }
        }
    }
    return leaf;
}

void TriangleBvh::set_child(Node& node, int side, const ChildBox& child) const {
    node.child[side] = child.index;
    node.count[side] = child.count;
    for (int k = 0; k < 3; ++k) {
        if (child.lo[k] > child.hi[k]) {  // the empty box
            node.lo[side][k] = std::numeric_limits<float>::infinity();
            node.hi[side][k] = -std::numeric_limits<float>::infinity();
            continue;
        }
        node.lo[side][k] = float_at_most(child.lo[k] - m_origin[k] - m_slack);
        node.hi[side][k] = float_at_least(child.hi[k] - m_origin[k] + m_slack);
    }
}

TriangleBvh::ChildBox TriangleBvh::build_node(std::uint32_t begin, std::uint32_t end, int bit) {
    if (end - begin <= m_leaf_triangles)
        return leaf_box(begin, end);
    const auto index = static_cast<std::uint32_t>(m_nodes.size());
    m_nodes.push_back({});
    // Split where the highest bit that differs across the range turns on; the middle when
    // every code is the same.
    while (bit >= 0 && ((m_codes[begin] >> bit) & 1u) == ((m_codes[end - 1] >> bit) & 1u))
        --bit;
    std::uint32_t split = begin + (end - begin) / 2;
    if (bit >= 0) {
        const std::uint32_t mask = 1u << bit;
        split = static_cast<std::uint32_t>(
            std::partition_point(m_codes.begin() + begin, m_codes.begin() + end,
                                 [&](std::uint32_t c) { return (c & mask) == 0; }) -
            m_codes.begin());
    }
    const ChildBox left = build_node(begin, split, bit - 1);
    const ChildBox right = build_node(split, end, bit - 1);
    set_child(m_nodes[index], 0, left);
    set_child(m_nodes[index], 1, right);
    ChildBox inner;
    inner.index = index;
    inner.count = 0;
    for (int k = 0; k < 3; ++k) {
        inner.lo[k] = std::min(left.lo[k], right.lo[k]);
        inner.hi[k] = std::max(left.hi[k], right.hi[k]);
    }
    return inner;
}

double TriangleBvh::nearest_squared(const Vec3d& p, double bound) const {
    return search(p, bound, nullptr);
}

double TriangleBvh::nearest_squared(const Vec3d& p, std::uint32_t& hint) const {
    if (m_triangles.empty())
        return std::numeric_limits<double>::infinity();
    if (hint >= m_triangles.size())
        hint = 0;
    const Triangle& guess = m_triangles[hint];
    const double start = point_triangle_squared(p, guess.a, guess.ab, guess.ac);
    return search(p, start, &hint);
}

double TriangleBvh::search(const Vec3d& p, double best, std::uint32_t* nearest) const {
    if (m_nodes.empty())
        return best;
    const Vec3d q = minus(p, m_origin);  // the boxes' frame
    struct Pending {
        std::uint32_t index, count;  // a child as its node stores it
        double distance;             // squared, to its box
    };
    Pending stack[128];
    int top = 0;
    stack[top++] = {0, 0, 0.0};
    while (top > 0) {
        const Pending pending = stack[--top];
        if (pending.distance >= best)
            continue;
        if (pending.count > 0) {
            for (std::uint32_t t = pending.index; t < pending.index + pending.count; ++t) {
                const Triangle& tri = m_triangles[t];
                const double d = point_triangle_squared(p, tri.a, tri.ab, tri.ac);
                if (d < best) {
                    best = d;
                    if (nearest != nullptr)
                        *nearest = t;
                }
            }
            continue;
        }
        const Node& node = m_nodes[pending.index];
        const double d0 = box_squared(q, node.lo[0], node.hi[0]);
        const double d1 = box_squared(q, node.lo[1], node.hi[1]);
        // The nearer child is popped first; when the point is in both boxes (or as near to
        // each), the one whose centre is nearer. On a noisy surface, whose leaves' boxes overlap,
        // that visits a third fewer nodes (measured on pmc sample --large's bumpy sphere).
        bool first_is_0 = d0 < d1;
        if (d0 == d1) {
            double c0 = 0, c1 = 0;
            for (int k = 0; k < 3; ++k) {
                const double a = 0.5 * (double(node.lo[0][k]) + double(node.hi[0][k])) - q[k];
                const double b = 0.5 * (double(node.lo[1][k]) + double(node.hi[1][k])) - q[k];
                c0 += a * a;
                c1 += b * b;
            }
            first_is_0 = c0 <= c1;
        }
        const int near_side = first_is_0 ? 0 : 1;
        const double near_distance = first_is_0 ? d0 : d1;
        const double far_distance = first_is_0 ? d1 : d0;
        if (far_distance < best) {
            const int side = 1 - near_side;
            stack[top++] = {node.child[side], node.count[side], far_distance};
        }
        if (near_distance < best)
            stack[top++] = {node.child[near_side], node.count[near_side], near_distance};
    }
    return best;
}

}  // namespace pmc::codec

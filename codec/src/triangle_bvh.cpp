#include "triangle_bvh.hpp"

#include <algorithm>

#include "bounding_box.hpp"

namespace pmc::codec {
namespace {

constexpr std::uint32_t k_leaf_triangles = 4;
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

double box_squared(const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
    double d = 0;
    for (int k = 0; k < 3; ++k) {
        const double below = lo[k] - p[k], above = p[k] - hi[k];
        const double gap = below > 0 ? below : (above > 0 ? above : 0.0);
        d += gap * gap;
    }
    return d;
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

void sort_spatially(std::vector<Vec3d>& points) {
    if (points.size() < 2)
        return;
    const BoundingBox box = bounding_box(points);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        keyed[i] = {morton_code(points[i], box), static_cast<std::uint32_t>(i)};
    std::sort(keyed.begin(), keyed.end());
    std::vector<Vec3d> sorted(points.size());
    for (std::size_t i = 0; i < keyed.size(); ++i)
        sorted[i] = points[keyed[i].second];
    points.swap(sorted);
}

void TriangleBvh::build(std::span<const Vec3d> points, std::span<const std::uint32_t> triangles) {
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
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t t = m_order[i];
        const Vec3d& a = points[triangles[3 * t]];
        m_triangles[i] = {a, minus(points[triangles[3 * t + 1]], a),
                          minus(points[triangles[3 * t + 2]], a)};
        m_scratch[i] = m_codes[t];
    }
    std::swap(m_codes, m_scratch);  // codes in sorted order, for the splits
    m_nodes.reserve(2 * (n / k_leaf_triangles) + 2);
    build_node(0, static_cast<std::uint32_t>(n), 3 * k_morton_bits_per_axis - 1);
}

std::uint32_t TriangleBvh::build_node(std::uint32_t begin, std::uint32_t end, int bit) {
    const auto index = static_cast<std::uint32_t>(m_nodes.size());
    m_nodes.push_back({});
    if (end - begin <= k_leaf_triangles) {
        Node& leaf = m_nodes[index];
        leaf.first = begin;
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
        return index;
    }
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
    const std::uint32_t left = build_node(begin, split, bit - 1);
    const std::uint32_t right = build_node(split, end, bit - 1);
    Node& node = m_nodes[index];
    node.first = right;
    node.count = 0;
    for (int k = 0; k < 3; ++k) {
        node.lo[k] = std::min(m_nodes[left].lo[k], m_nodes[right].lo[k]);
        node.hi[k] = std::max(m_nodes[left].hi[k], m_nodes[right].hi[k]);
    }
    return index;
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
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = m_nodes[stack[--top]];
        if (box_squared(p, node.lo, node.hi) >= best)
            continue;
        if (node.count > 0) {
            for (std::uint32_t t = node.first; t < node.first + node.count; ++t) {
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
        const std::uint32_t left = static_cast<std::uint32_t>(&node - m_nodes.data()) + 1;
        const std::uint32_t right = node.first;
        const double dl = box_squared(p, m_nodes[left].lo, m_nodes[left].hi);
        const double dr = box_squared(p, m_nodes[right].lo, m_nodes[right].hi);
        // The nearer child is popped first; when the point is in both boxes (or as near to
        // each), the one whose centre is nearer. On a noisy surface, whose leaves' boxes overlap,
        // that visits a third fewer nodes (measured on pmc sample --large's bumpy sphere).
        bool left_first = dl < dr;
        if (dl == dr) {
            double cl = 0, cr = 0;
            for (int k = 0; k < 3; ++k) {
                const double a = 0.5 * (m_nodes[left].lo[k] + m_nodes[left].hi[k]) - p[k];
                const double b = 0.5 * (m_nodes[right].lo[k] + m_nodes[right].hi[k]) - p[k];
                cl += a * a;
                cr += b * b;
            }
            left_first = cl <= cr;
        }
        if (left_first) {
            if (dr < best)
                stack[top++] = right;
            if (dl < best)
                stack[top++] = left;
        } else {
            if (dl < best)
                stack[top++] = left;
            if (dr < best)
                stack[top++] = right;
        }
    }
    return best;
}

}  // namespace pmc::codec

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>

#include "pmc/codec/triangulate.hpp"

#include "large_array.hpp"
#include "stamp_set.hpp"
#include "unit_scale.hpp"

namespace pmc::codec {
namespace {

// The share of a diagonal's length charged whatever it bends: breaks ties between the
// triangulations of a flat polygon in favour of short diagonals (well-shaped triangles).
constexpr double k_length_weight = 0.01;

struct UnitNormal {
    Vec3d n{0, 0, 0};
    bool degenerate = true;
};

Vec3d minus(const Vec3d& a, const Vec3d& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

double length(const Vec3d& v) {
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

UnitNormal triangle_normal(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d u = minus(b, a), w = minus(c, a);
    const Vec3d n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double len = length(n);
    if (!(len > 0))
        return {};
    return {{n[0] / len, n[1] / len, n[2] / len}, false};
}

// sin(theta / 2) for the angle theta between two unit normals; a degenerate triangle counts
// as folded all the way, so slivers are avoided where the polygon allows.
double bending(const UnitNormal& a, const UnitNormal& b) {
    if (a.degenerate || b.degenerate)
        return 1.0;
    return 0.5 * length(minus(a.n, b.n));
}

bool lexicographically_less(const Vec3d& a, const Vec3d& b) {
    if (a[0] != b[0])
        return a[0] < b[0];
    if (a[1] != b[1])
        return a[1] < b[1];
    return a[2] < b[2];
}

// The dynamic programme over one polygon's chords, with its tables kept for the next polygon.
class SurfaceTriangulator {
  public:
    void run(std::span<const Vec3d> positions, std::span<const std::uint32_t> corners,
             std::span<const Vec3d> outside, std::vector<std::uint32_t>& triangles) {
        load(positions, corners, outside);
        solve();
        emit(triangles);
    }

  private:
    // The cycle from its corner with the smallest position, so both sides of the codec, whose
    // cycles may start at different corners, triangulate alike.
    void load(std::span<const Vec3d> positions, std::span<const std::uint32_t> corners,
              std::span<const Vec3d> outside) {
        m_degree = corners.size();
        std::size_t first = 0;
        for (std::size_t i = 1; i < m_degree; ++i) {
            if (lexicographically_less(positions[corners[i]], positions[corners[first]]))
                first = i;
        }
        m_corners.resize(m_degree);
        m_points.resize(m_degree);
        m_outside.resize(m_degree);
        double largest = 0;
        for (std::size_t i = 0; i < m_degree; ++i) {
            const std::size_t from = (first + i) % m_degree;
            m_corners[i] = corners[from];
            m_points[i] = positions[m_corners[i]];
            for (const double c : m_points[i])
                largest = std::max(largest, std::abs(c));
            m_outside[i] = UnitNormal{};
            if (!outside.empty()) {
                const Vec3d& n = outside[from];
                m_outside[i] = {n, !(n[0] != 0 || n[1] != 0 || n[2] != 0)};
            }
        }
        // Costs and normals scale with the polygon; at extreme scales they would overflow.
        if (const double scale = unit_scale(largest); scale != 1)
            scale_points(scale);
        const std::size_t cells = m_degree * m_degree;
        m_cost.assign(cells, 0.0);
        m_apex.assign(cells, 0);
        m_normal.assign(cells, UnitNormal{});
    }

    [[gnu::noinline]] void scale_points(double scale) {
        for (Vec3d& p : m_points) {
            for (double& c : p)
                c *= scale;
        }
    }

    std::size_t cell(std::size_t i, std::size_t j) const { return i * m_degree + j; }

    // What joining triangle (i, k, j) to the best triangle of sub-polygon (a, b) across their
    // chord costs, or, when (a, b) is a polygon edge, to the face across it (nothing when that
    // face's normal is unknown).
    double chord_cost(std::size_t a, std::size_t b, const UnitNormal& triangle) const {
        const double len = length(minus(m_points[b], m_points[a]));
        if (b == a + 1)
            return edge_cost(a, len, triangle);
        return len * (bending(triangle, m_normal[cell(a, b)]) + k_length_weight);
    }

    // Edge `a` runs from corner a to corner a + 1 (the last from corner d - 1 to corner 0).
    double edge_cost(std::size_t a, double len, const UnitNormal& triangle) const {
        if (m_outside[a].degenerate)
            return 0.0;
        return len * bending(triangle, m_outside[a]);
    }

    void solve() {
        for (std::size_t span = 2; span < m_degree; ++span) {
            for (std::size_t i = 0; i + span < m_degree; ++i) {
                const std::size_t j = i + span;
                double best = std::numeric_limits<double>::infinity();
                const bool root = span == m_degree - 1;
                const double closing = root ? length(minus(m_points[0], m_points[j])) : 0.0;
                UnitNormal first{};
                for (std::size_t k = i + 1; k < j; ++k) {
                    const UnitNormal n = triangle_normal(m_points[i], m_points[k], m_points[j]);
                    double cost = m_cost[cell(i, k)] + m_cost[cell(k, j)] + chord_cost(i, k, n) +
                                  chord_cost(k, j, n);
                    if (root)  // the polygon's last edge, from corner d - 1 back to 0
                        cost += edge_cost(j, closing, n);
                    if (k == i + 1)
                        first = n;
                    if (cost < best) {
                        best = cost;
                        m_apex[cell(i, j)] = static_cast<std::uint32_t>(k);
                        m_normal[cell(i, j)] = n;
                    }
                }
                // When no cost is below infinity (a coordinate that is not finite), the first
                // apex: every sub-polygon keeps an apex strictly inside it, so emit() ends.
                if (!(best < std::numeric_limits<double>::infinity())) {
                    m_apex[cell(i, j)] = static_cast<std::uint32_t>(i + 1);
                    m_normal[cell(i, j)] = first;
                }
                m_cost[cell(i, j)] = best;
            }
        }
    }

    void emit(std::vector<std::uint32_t>& triangles) {
        m_stack.clear();
        m_stack.push_back({0, static_cast<std::uint32_t>(m_degree - 1)});
        while (!m_stack.empty()) {
            const auto [i, j] = m_stack.back();
            m_stack.pop_back();
            const std::uint32_t k = m_apex[cell(i, j)];
            triangles.insert(triangles.end(), {m_corners[i], m_corners[k], m_corners[j]});
            if (k > i + 1)
                m_stack.push_back({i, k});
            if (j > k + 1)
                m_stack.push_back({k, j});
        }
    }

    std::size_t m_degree = 0;
    std::vector<std::uint32_t> m_corners;
    std::vector<Vec3d> m_points;
    std::vector<double> m_cost;
    std::vector<std::uint32_t> m_apex;
    std::vector<UnitNormal> m_normal;
    std::vector<UnitNormal> m_outside;  // per polygon edge: the face across it
    std::vector<std::array<std::uint32_t, 2>> m_stack;
};

void fan(std::span<const std::uint32_t> corners, std::vector<std::uint32_t>& triangles) {
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)
        triangles.insert(triangles.end(), {corners[0], corners[k], corners[k + 1]});
}

void triangulate_with(SurfaceTriangulator& surface, std::span<const Vec3d> positions,
                      std::span<const std::uint32_t> corners, std::span<const Vec3d> outside,
                      Triangulation rule, std::vector<std::uint32_t>& triangles) {
    if (corners.size() < 3)
        return;
    if (corners.size() == 3 || rule == Triangulation::fan ||
        corners.size() > k_max_surface_degree) {
        fan(corners, triangles);
        return;
    }
    surface.run(positions, corners, outside, triangles);
}

// The Newell normal of a polygon's corners, unnormalized, with the largest magnitude among
// their coordinates; or with each coordinate multiplied by `scale` first (Scaled).
template <bool Scaled>
Vec3d newell_normal(std::span<const Vec3d> positions, std::span<const std::uint32_t> face,
                    double scale, double& largest) {
    Vec3d n{0, 0, 0};
    largest = 0;
    for (std::size_t i = 0; i < face.size(); ++i) {
        Vec3d p = positions[face[i]];
        Vec3d q = positions[face[i + 1 == face.size() ? 0 : i + 1]];
        for (int k = 0; k < 3; ++k) {
            largest = std::max(largest, std::abs(p[k]));
            if constexpr (Scaled) {
                p[k] *= scale;
                q[k] *= scale;
            }
        }
        n[0] += (p[1] - q[1]) * (p[2] + q[2]);
        n[1] += (p[2] - q[2]) * (p[0] + q[0]);
        n[2] += (p[0] - q[0]) * (p[1] + q[1]);
    }
    return n;
}

// Face f's unit Newell normal (zero when degenerate); a face at an extreme scale is measured
// again at one near 1 (unit_scale.hpp), which gives the normal it has there.
Vec3d face_normal(const Mesh& mesh, std::size_t f) {
    const auto face = mesh.face(f);
    double largest = 0;
    Vec3d n = newell_normal<false>(mesh.positions, face, 1.0, largest);
    if (const double scale = unit_scale(largest); scale != 1)
        n = newell_normal<true>(mesh.positions, face, scale, largest);
    const double len = length(n);
    return len > 0 ? Vec3d{n[0] / len, n[1] / len, n[2] / len} : Vec3d{0, 0, 0};
}

// The normals of the faces across polygon edges, each computed when first asked for: only
// the faces beside polygons are (most of a triangulated LOD's faces are triangles).
class FaceNormals {
  public:
    void reset(std::size_t faces) {
        m_normals.resize(faces);
        m_known.reset(faces);
    }
    const Vec3d& of(const Mesh& mesh, std::uint32_t f) {
        if (!m_known.contains(f)) {
            m_normals[f] = face_normal(mesh, f);
            m_known.insert(f);
        }
        return m_normals[f];
    }

  private:
    LargeVector<Vec3d> m_normals;
    StampSet m_known;
};

// The working arrays of faces_across().
struct Adjacency {
    LargeVector<std::uint32_t> face_of, next_vertex, start, by_vertex, fill, across;
};

// For every corner c of every polygon (a face of more than 3 corners, the only faces the
// surface rule looks across from), the face across the edge from c to the next corner
// (UINT32_MAX on a boundary, or where the edge is not shared by exactly two faces), into
// a.across; other corners get UINT32_MAX, or their face across when a polygon is across. The
// corners are bucketed by their vertex (a counting sort), and corner a -> b finds its partner
// b -> a among b's corners; a pair found answers both corners. Deterministic (no hashing);
// work O(polygon corners * valence).
void faces_across(const Mesh& mesh, Adjacency& a) {
    const std::size_t corners = mesh.face_indices.size();
    a.face_of.resize(corners);
    a.next_vertex.resize(corners);
    for (std::uint32_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        for (std::size_t i = 0; i < face.size(); ++i) {
            a.face_of[mesh.face_offsets[f] + i] = f;
            a.next_vertex[mesh.face_offsets[f] + i] = face[i + 1 == face.size() ? 0 : i + 1];
        }
    }
    a.start.assign(mesh.vertex_count() + 1, 0);
    a.by_vertex.resize(corners);
    for (const std::uint32_t v : mesh.face_indices)
        ++a.start[v + 1];
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
        a.start[v + 1] += a.start[v];
    a.fill.assign(a.start.begin(), a.start.end() - 1);
    for (std::uint32_t c = 0; c < corners; ++c)
        a.by_vertex[a.fill[mesh.face_indices[c]]++] = c;
    a.across.assign(corners, UINT32_MAX);
    for (std::uint32_t c = 0; c < corners; ++c) {
        if (a.across[c] != UINT32_MAX || mesh.face_degree(a.face_of[c]) <= 3)
            continue;  // answered with its partner, or not a polygon's
        const std::uint32_t from = mesh.face_indices[c], to = a.next_vertex[c];
        std::uint32_t partner = UINT32_MAX, opposite = 0, alongside = 0;
        for (std::uint32_t i = a.start[to]; i < a.start[to + 1]; ++i) {
            const std::uint32_t d = a.by_vertex[i];
            if (a.next_vertex[d] == from) {
                partner = d;
                ++opposite;
            }
        }
        // Other corners from -> to (faces oriented against each other, or an edge of three
        // faces or more) leave the edge without a single face across.
        for (std::uint32_t i = a.start[from]; i < a.start[from + 1]; ++i) {
            const std::uint32_t d = a.by_vertex[i];
            alongside += d != c && a.next_vertex[d] == to;
        }
        // The partner's own test finds c alone each way, so it passes exactly when c's does.
        if (opposite == 1 && alongside == 0) {
            a.across[c] = a.face_of[partner];
            a.across[partner] = a.face_of[c];
        }
    }
}

}  // namespace

void triangulate_polygon(std::span<const Vec3d> positions, std::span<const std::uint32_t> corners,
                         Triangulation rule, std::vector<std::uint32_t>& triangles,
                         std::span<const Vec3d> outside_normals) {
    SurfaceTriangulator surface;
    triangulate_with(surface, positions, corners, outside_normals, rule, triangles);
}

struct Triangulator::Scratch {
    SurfaceTriangulator surface;
    FaceNormals normals;
    std::vector<Vec3d> outside;
    Adjacency adjacency;
};

Triangulator::Triangulator() : m_scratch(std::make_unique<Scratch>()) {}
Triangulator::~Triangulator() = default;

void Triangulator::run(const Mesh& mesh, Triangulation rule,
                       std::vector<std::uint32_t>& triangles) {
    triangles.clear();
    triangles.reserve(
        3 * (mesh.face_indices.size() - std::min(mesh.face_indices.size(), 2 * mesh.face_count())));
    Scratch& s = *m_scratch;
    bool polygons = false;
    for (std::size_t f = 0; f < mesh.face_count() && !polygons; ++f)
        polygons = mesh.face_degree(f) > 3;
    if (rule == Triangulation::surface && polygons) {
        s.normals.reset(mesh.face_count());
        faces_across(mesh, s.adjacency);
    }
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        s.outside.clear();
        if (rule == Triangulation::surface && mesh.face_degree(f) > 3) {
            for (std::uint32_t c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
                const std::uint32_t across = s.adjacency.across[c];
                s.outside.push_back(across == UINT32_MAX ? Vec3d{0, 0, 0}
                                                         : s.normals.of(mesh, across));
            }
        }
        triangulate_with(s.surface, mesh.positions, mesh.face(f), s.outside, rule, triangles);
    }
}

Mesh triangulate(const Mesh& mesh, Triangulation rule) {
    Mesh out;
    out.positions = mesh.positions;
    Triangulator triangulator;
    triangulator.run(mesh, rule, out.face_indices);
    out.face_offsets.resize(out.face_indices.size() / 3 + 1);
    for (std::size_t t = 0; t < out.face_offsets.size(); ++t)
        out.face_offsets[t] = static_cast<std::uint32_t>(3 * t);
    out.line_offsets = mesh.line_offsets;
    out.line_indices = mesh.line_indices;
    out.point_indices = mesh.point_indices;
    return out;
}

}  // namespace pmc::codec

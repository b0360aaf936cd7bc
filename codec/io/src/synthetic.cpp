#include "pmc/io/synthetic.hpp"

#include "synthetic_parts.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace pmc::io::synthetic {

namespace {

using detail::add_vertex;
using detail::append;

// --- Portable helpers --------------------------------------------------------------------
// The families are built from +, -, *, / and sqrt only (all correctly rounded in IEEE-754), so
// a family has the same bits on every platform and can feed golden streams. libm's sin and cos
// are not correctly rounded and differ between C libraries, hence the series below.

constexpr double k_pi = 3.14159265358979323846;

struct CosSin {
    double c = 1;
    double s = 0;
};

// cos and sin of x for 0 <= x <= pi/4 by their Taylor series; the first omitted term is below
// 1e-19, far under half an ulp of the result.
CosSin series_cos_sin(double x) {
    const double x2 = x * x;
    double s = 1;
    double c = 1;
    for (int k = 9; k >= 1; --k) {
        s = 1 - s * x2 / ((2.0 * k) * (2.0 * k + 1));
        c = 1 - c * x2 / ((2.0 * k - 1) * (2.0 * k));
    }
    return {c, s * x};
}

// The point at `numerator / denominator` of a full turn on the unit circle. The fraction is
// reduced exactly in integers to a quarter turn, then to an eighth, before the series.
CosSin turn(std::int64_t numerator, std::int64_t denominator) {
    assert(denominator > 0);
    const std::int64_t t = ((numerator % denominator) + denominator) % denominator;
    const std::int64_t quadrant = 4 * t / denominator;
    const std::int64_t rest = 4 * t - quadrant * denominator;  // in quarter turns / denominator
    CosSin in_quadrant;
    if (2 * rest <= denominator) {
        in_quadrant = series_cos_sin(static_cast<double>(rest) / denominator * (k_pi / 2));
    } else {
        const CosSin complement =
            series_cos_sin(static_cast<double>(denominator - rest) / denominator * (k_pi / 2));
        in_quadrant = {complement.s, complement.c};
    }
    const double c = in_quadrant.c;
    const double s = in_quadrant.s;
    switch (quadrant) {
        case 0:
            return {c, s};
        case 1:
            return {-s, c};
        case 2:
            return {-c, -s};
        default:
            return {s, -c};
    }
}

// A 32-bit integer mixer (a murmur-style finalizer): the noise source, identical everywhere.
std::uint32_t hash32(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

std::uint32_t hash2(std::uint32_t a, std::uint32_t b) {
    return hash32(a ^ hash32(b + 0x9e3779b9U));
}

// Uniform in [-1, 1), exactly representable.
double signed_noise(std::uint32_t key, std::uint32_t seed) {
    return static_cast<double>(hash2(key, seed)) / 2147483648.0 - 1.0;
}

Vec3d normalized(const Vec3d& p) {
    const double length = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return {p[0] / length, p[1] / length, p[2] / length};
}

// Removes the vertices no face uses, keeping the others in their order.
Mesh without_unused_vertices(const Mesh& mesh) {
    constexpr std::uint32_t k_unused = UINT32_MAX;
    std::vector<std::uint32_t> new_index(mesh.vertex_count(), k_unused);
    for (std::uint32_t v : mesh.face_indices)
        new_index[v] = 0;
    Mesh result;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        if (new_index[v] != k_unused)
            new_index[v] = add_vertex(result, mesh.positions[v]);
    }
    result.face_offsets = mesh.face_offsets;
    result.face_indices.reserve(mesh.face_indices.size());
    for (std::uint32_t v : mesh.face_indices)
        result.face_indices.push_back(new_index[v]);
    return result;
}

// --- Tori ------------------------------------------------------------------------------------

// The torus point at fractions (u, v) of a turn around the axis and around the tube. Its
// outward normal has the direction of d/du x d/dv, so faces counter-clockwise in (u, v) face
// outward.
Vec3d torus_point(std::int64_t u_num, std::int64_t u_den, std::int64_t v_num, std::int64_t v_den) {
    constexpr double k_major = 1.0;
    constexpr double k_minor = 0.4;
    const CosSin u = turn(u_num, u_den);
    const CosSin v = turn(v_num, v_den);
    const double ring = k_major + k_minor * v.c;
    return {ring * u.c, ring * u.s, k_minor * v.s};
}

// A torus of nu x nv vertices; vertex (i, j) has index (j mod nv) * nu + (i mod nu).
struct TorusGrid {
    int nu;
    int nv;
    std::uint32_t operator()(int i, int j) const {
        const int wrapped_i = ((i % nu) + nu) % nu;
        const int wrapped_j = ((j % nv) + nv) % nv;
        return static_cast<std::uint32_t>(wrapped_j * nu + wrapped_i);
    }
};

Mesh torus_vertices(int nu, int nv) {
    Mesh mesh;
    mesh.positions.reserve(static_cast<std::size_t>(nu) * nv);
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i)
            add_vertex(mesh, torus_point(i, nu, j, nv));
    }
    return mesh;
}

// --- Honeycombs ------------------------------------------------------------------------------
// Hexagons are the dual of the triangular lattice: hexagon (i, j) sits on lattice point
// i * a1 + j * a2 (a1 = (1, 0), a2 = (1/2, sqrt(3)/2)); its corners are the centroids of the six
// lattice triangles around that point. Triangle "up" (i, j) is (i, j), (i+1, j), (i, j+1);
// "down" (i, j) is (i+1, j), (i+1, j+1), (i, j+1).

struct HoneycombCorner {
    int down;  // 0: up triangle, 1: down triangle
    int i;
    int j;
    auto operator<=>(const HoneycombCorner&) const = default;
};

// The corners of hexagon (i, j), counter-clockwise in the lattice plane.
std::array<HoneycombCorner, 6> hexagon_corners(int i, int j) {
    return {
        {{0, i, j}, {1, i - 1, j}, {0, i - 1, j}, {1, i - 1, j - 1}, {0, i, j - 1}, {1, i, j - 1}}};
}

// A corner's lattice coordinates, times 3 so that they stay integers.
std::array<std::int64_t, 2> corner_lattice3(const HoneycombCorner& corner) {
    const int shift = corner.down == 0 ? 1 : 2;
    return {3 * std::int64_t{corner.i} + shift, 3 * std::int64_t{corner.j} + shift};
}

// A closed honeycomb on an n x m lattice torus (n, m >= 3).
Mesh hexagon_torus(int n, int m) {
    assert(n >= 3 && m >= 3);
    Mesh mesh;
    auto corner_index = [&](const HoneycombCorner& c) {
        const int i = ((c.i % n) + n) % n;
        const int j = ((c.j % m) + m) % m;
        return static_cast<std::uint32_t>(2 * (j * n + i) + c.down);
    };
    for (int j = 0; j < m; ++j) {
        for (int i = 0; i < n; ++i) {
            for (int down = 0; down < 2; ++down) {
                const auto lattice = corner_lattice3({down, i, j});
                add_vertex(mesh, torus_point(lattice[0], 3 * n, lattice[1], 3 * m));
            }
        }
    }
    std::array<std::uint32_t, 6> face{};
    for (int j = 0; j < m; ++j) {
        for (int i = 0; i < n; ++i) {
            const auto corners = hexagon_corners(i, j);
            for (int k = 0; k < 6; ++k)
                face[k] = corner_index(corners[k]);
            mesh.add_face(face);
        }
    }
    return mesh;
}

// --- Mixed degrees ---------------------------------------------------------------------------

// One run of cells in an even row of mixed_degree_surface: `cells` cells become a face of
// degree `degree` (plus a triangle when `leading_triangle`).
struct MixedRun {
    int cells;
    bool leading_triangle;
};

// Sum of cells: 12, so a row of 12 cells shows every degree 3..8.
constexpr std::array<MixedRun, 6> k_mixed_runs = {{
    {1, false},  // quad (4)
    {2, false},  // hexagon (6)
    {2, true},   // triangle (3) + pentagon (5)
    {3, false},  // octagon (8)
    {3, true},   // triangle (3) + heptagon (7)
    {1, true},   // two triangles (3, 3)
}};

// Cells i .. i+cells-1 of row j as one face (the vertical edges between them removed); with a
// leading triangle, cell i is first cut along its diagonal (i+1, j)-(i, j+1).
void add_mixed_run(Mesh& mesh, const TorusGrid& at, int i, int j, const MixedRun& run) {
    std::vector<std::uint32_t> face;
    int first = i;
    if (run.leading_triangle) {
        mesh.add_face({at(i, j), at(i + 1, j), at(i, j + 1)});
        first = i + 1;
    }
    for (int x = first; x <= i + run.cells; ++x)
        face.push_back(at(x, j));
    for (int x = i + run.cells; x >= first; --x)
        face.push_back(at(x, j + 1));
    if (run.leading_triangle)
        face.push_back(at(i, j + 1));
    mesh.add_face(face);
}

void add_mixed_even_row(Mesh& mesh, const TorusGrid& at, int j) {
    std::size_t kind = hash2(static_cast<std::uint32_t>(j), 17) % k_mixed_runs.size();
    int i = 0;
    while (i < at.nu) {
        const MixedRun& run = k_mixed_runs[kind];
        if (i + run.cells > at.nu) {
            add_mixed_run(mesh, at, i, j, k_mixed_runs[0]);
            i += 1;
            continue;
        }
        add_mixed_run(mesh, at, i, j, run);
        i += run.cells;
        kind = (kind + 1) % k_mixed_runs.size();
    }
}

// Odd rows: quads, some cut into two triangles along either diagonal.
void add_mixed_odd_row(Mesh& mesh, const TorusGrid& at, int j) {
    for (int i = 0; i < at.nu; ++i) {
        const std::uint32_t a = at(i, j);
        const std::uint32_t b = at(i + 1, j);
        const std::uint32_t c = at(i + 1, j + 1);
        const std::uint32_t d = at(i, j + 1);
        switch (hash2(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)) % 4) {
            case 0:
                mesh.add_face({a, b, c});
                mesh.add_face({a, c, d});
                break;
            case 1:
                mesh.add_face({a, b, d});
                mesh.add_face({b, c, d});
                break;
            default:
                mesh.add_face({a, b, c, d});
                break;
        }
    }
}

// --- The high-valence cone -------------------------------------------------------------------

// Faces joining an outer ring (k vertices, at `outer`) to an inner ring of m < k vertices (at
// `inner`), below it: segment s spans outer vertices start(s)..start(s+1). Outer ring edges are
// used here in decreasing order, inner ring edges in increasing order.
void add_ring_band(Mesh& mesh, std::uint32_t outer, int k, std::uint32_t inner, int m) {
    auto start = [&](int s) { return static_cast<int>(static_cast<std::int64_t>(s) * k / m); };
    std::vector<std::uint32_t> face;
    for (int s = 0; s < m; ++s) {
        face.clear();
        for (int x = start(s + 1); x >= start(s); --x) {
            face.push_back(outer + static_cast<std::uint32_t>(x % k));
        }
        face.push_back(inner + static_cast<std::uint32_t>(s));
        face.push_back(inner + static_cast<std::uint32_t>((s + 1) % m));
        mesh.add_face(face);
    }
}

// --- Grids -----------------------------------------------------------------------------------

// An nx x ny grid of quads with vertex (i, j) at index j * (nx + 1) + i; only the cells for
// which keep(i, j) holds become faces (the vertices stay, used or not).
template <typename Keep>
Mesh quad_cells(int nx, int ny, Keep keep) {
    assert(nx >= 1 && ny >= 1);
    Mesh mesh;
    const int n = std::max(nx, ny);
    for (int j = 0; j <= ny; ++j) {
        for (int i = 0; i <= nx; ++i) {
            // A gentle swell keeps the grid from being planar.
            const double z = 0.05 * turn(i, nx).s * turn(j, ny).c;
            add_vertex(mesh, {static_cast<double>(i) / n, static_cast<double>(j) / n, z});
        }
    }
    auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            if (keep(i, j))
                mesh.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
    return mesh;
}

// A quad sphere: the cube [0, n]^3 cut into n x n quads per side, projected onto the sphere.
Mesh quad_sphere(int n) {
    assert(n >= 1);
    struct Side {
        int axis;   // the coordinate held fixed
        int value;  // 0 or 1 (times n)
        int u;      // the axes of the side's parameters; u x v points outward
        int v;
    };
    constexpr std::array<Side, 6> k_sides = {
        {{0, 1, 1, 2}, {0, 0, 2, 1}, {1, 1, 2, 0}, {1, 0, 0, 2}, {2, 1, 0, 1}, {2, 0, 1, 0}}};
    Mesh mesh;
    std::map<std::array<int, 3>, std::uint32_t> index_of;
    auto point = [&](const Side& side, int a, int b) {
        std::array<int, 3> lattice{};
        lattice[side.axis] = side.value * n;
        lattice[side.u] = a;
        lattice[side.v] = b;
        auto [it, inserted] = index_of.try_emplace(lattice, 0);
        if (inserted) {
            const double half = n / 2.0;
            it->second = add_vertex(
                mesh, normalized({lattice[0] - half, lattice[1] - half, lattice[2] - half}));
        }
        return it->second;
    };
    for (const Side& side : k_sides) {
        for (int b = 0; b < n; ++b) {
            for (int a = 0; a < n; ++a) {
                mesh.add_face({point(side, a, b), point(side, a + 1, b), point(side, a + 1, b + 1),
                               point(side, a, b + 1)});
            }
        }
    }
    return mesh;
}

// Inserts `count` unused vertices between the used ones (every `stride`-th index), renumbering
// the faces: unused vertices then sit at the start, in the middle and at the end.
Mesh interleave_unused_vertices(const Mesh& mesh, int count, int stride) {
    Mesh result;
    std::vector<std::uint32_t> new_index(mesh.vertex_count());
    int inserted = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        if (inserted < count && v % static_cast<std::size_t>(stride) == 0) {
            const auto& p = mesh.positions[v];
            add_vertex(result, {p[0] * 0.5, p[1] * 0.5, p[2] * 0.5});
            ++inserted;
        }
        new_index[v] = add_vertex(result, mesh.positions[v]);
    }
    for (; inserted < count; ++inserted)
        add_vertex(result, {0.25, 0.125 * inserted, 0});
    result.face_offsets = mesh.face_offsets;
    for (std::uint32_t v : mesh.face_indices)
        result.face_indices.push_back(new_index[v]);
    return result;
}

}  // namespace

Mesh split_edges(const Mesh& mesh) {
    Mesh out;
    out.positions = mesh.positions;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> middle;
    for (std::size_t f = 0; f + 1 < mesh.face_offsets.size(); ++f) {
        std::vector<std::uint32_t> face;
        const std::uint32_t begin = mesh.face_offsets[f], end = mesh.face_offsets[f + 1];
        for (std::uint32_t c = begin; c < end; ++c) {
            const std::uint32_t a = mesh.face_indices[c];
            const std::uint32_t b = mesh.face_indices[c + 1 == end ? begin : c + 1];
            const auto key = std::minmax(a, b);
            auto [it, added] = middle.try_emplace({key.first, key.second},
                                                  static_cast<std::uint32_t>(out.positions.size()));
            if (added) {
                const Vec3d& p = mesh.positions[a];
                const Vec3d& q = mesh.positions[b];
                out.positions.push_back({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
            }
            face.push_back(a);
            face.push_back(it->second);
        }
        out.add_face(face);
    }
    return out;
}

Mesh quad_grid(int nx, int ny) {
    return quad_cells(nx, ny, [](int, int) { return true; });
}

Mesh quad_torus(int nu, int nv) {
    assert(nu >= 3 && nv >= 3);
    Mesh mesh = torus_vertices(nu, nv);
    const TorusGrid at{nu, nv};
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            mesh.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
    return mesh;
}

Mesh triangle_sphere(int subdivisions) {
    assert(subdivisions >= 0);
    // The golden-ratio icosahedron, faces counter-clockwise seen from outside.
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    Mesh mesh;
    const std::array<Vec3d, 12> corners = {{{-1, t, 0},
                                            {1, t, 0},
                                            {-1, -t, 0},
                                            {1, -t, 0},
                                            {0, -1, t},
                                            {0, 1, t},
                                            {0, -1, -t},
                                            {0, 1, -t},
                                            {t, 0, -1},
                                            {t, 0, 1},
                                            {-t, 0, -1},
                                            {-t, 0, 1}}};
    for (const Vec3d& p : corners)
        add_vertex(mesh, normalized(p));
    std::vector<std::array<std::uint32_t, 3>> faces = {
        {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int level = 0; level < subdivisions; ++level) {
        // Each edge's midpoint is made once and shared by both its faces (welded).
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint_of;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            auto [it, inserted] = midpoint_of.try_emplace(std::minmax(a, b), 0);
            if (inserted) {
                const Vec3d& p = mesh.positions[a];
                const Vec3d& q = mesh.positions[b];
                it->second = add_vertex(mesh, normalized({p[0] + q[0], p[1] + q[1], p[2] + q[2]}));
            }
            return it->second;
        };
        std::vector<std::array<std::uint32_t, 3>> finer;
        finer.reserve(faces.size() * 4);
        for (const auto& [a, b, c] : faces) {
            const std::uint32_t ab = midpoint(a, b);
            const std::uint32_t bc = midpoint(b, c);
            const std::uint32_t ca = midpoint(c, a);
            finer.push_back({a, ab, ca});
            finer.push_back({b, bc, ab});
            finer.push_back({c, ca, bc});
            finer.push_back({ab, bc, ca});
        }
        faces = std::move(finer);
    }
    for (const auto& face : faces)
        mesh.add_face(face);
    return mesh;
}

Mesh hexagon_patch(int rings) {
    assert(rings >= 0);
    Mesh mesh;
    std::map<HoneycombCorner, std::uint32_t> index_of;
    const double height = std::sqrt(3.0) / 2.0;
    std::array<std::uint32_t, 6> face{};
    for (int j = -rings; j <= rings; ++j) {
        for (int i = -rings; i <= rings; ++i) {
            if (std::abs(i + j) > rings)
                continue;  // outside the hexagonal region
            const auto corners = hexagon_corners(i, j);
            for (int k = 0; k < 6; ++k) {
                auto [it, inserted] = index_of.try_emplace(corners[k], 0);
                if (inserted) {
                    const auto lattice = corner_lattice3(corners[k]);
                    const double a = lattice[0] / 3.0;
                    const double b = lattice[1] / 3.0;
                    const double x = a + b / 2;
                    const double y = b * height;
                    // A shallow dome, so the patch is not planar.
                    it->second = add_vertex(mesh, {x, y, -0.02 * (x * x + y * y)});
                }
                face[k] = it->second;
            }
            mesh.add_face(face);
        }
    }
    return mesh;
}

Mesh mixed_degree_surface(int n) {
    assert(n >= 12);
    // A quad torus whose even rows merge runs of cells into faces of degree 4..8 (with
    // triangles), and whose odd rows cut some quads into triangles. A merge removes an edge and
    // lowers the valence of its two ends by one; only even rows merge and the row count is
    // even, so every vertex loses at most one edge and keeps a valence of at least 3.
    const int nu = n;
    const int nv = n + (n % 2);
    Mesh mesh = torus_vertices(nu, nv);
    const TorusGrid at{nu, nv};
    for (int j = 0; j < nv; ++j) {
        if (j % 2 == 0) {
            add_mixed_even_row(mesh, at, j);
        } else {
            add_mixed_odd_row(mesh, at, j);
        }
    }
    return mesh;
}

Mesh high_valence_fan(int valence) {
    assert(valence >= 3);
    // A cone (apex on top, joined to a ring of `valence` vertices) over a bowl of rings, each
    // about half the size of the one above, closed by a small cap face.
    std::vector<int> ring_sizes = {valence};
    while (ring_sizes.back() >= 6)
        ring_sizes.push_back(ring_sizes.back() / 2);
    const auto levels = static_cast<std::int64_t>(ring_sizes.size());

    Mesh mesh;
    const std::uint32_t apex = add_vertex(mesh, {0, 0, 1});
    std::vector<std::uint32_t> ring_start;
    for (std::int64_t level = 0; level < levels; ++level) {
        const CosSin latitude = turn(level, 4 * levels);  // 0 .. just above the south pole
        const int k = ring_sizes[static_cast<std::size_t>(level)];
        ring_start.push_back(static_cast<std::uint32_t>(mesh.positions.size()));
        for (int x = 0; x < k; ++x) {
            const CosSin around = turn(x, k);
            add_vertex(mesh, {latitude.c * around.c, latitude.c * around.s, -latitude.s});
        }
    }
    for (int x = 0; x < valence; ++x) {
        mesh.add_face({apex, ring_start[0] + static_cast<std::uint32_t>(x),
                       ring_start[0] + static_cast<std::uint32_t>((x + 1) % valence)});
    }
    for (std::size_t level = 0; level + 1 < ring_sizes.size(); ++level) {
        add_ring_band(mesh, ring_start[level], ring_sizes[level], ring_start[level + 1],
                      ring_sizes[level + 1]);
    }
    std::vector<std::uint32_t> cap;
    for (int x = ring_sizes.back() - 1; x >= 0; --x) {
        cap.push_back(ring_start.back() + static_cast<std::uint32_t>(x));
    }
    mesh.add_face(cap);
    return mesh;
}

Mesh large_polygon_prism(int sides) {
    assert(sides >= 3);
    Mesh mesh;
    const auto n = static_cast<std::uint32_t>(sides);
    for (int z = 0; z < 2; ++z) {
        for (int x = 0; x < sides; ++x) {
            const CosSin around = turn(x, sides);
            add_vertex(mesh, {around.c, around.s, static_cast<double>(z)});
        }
    }
    std::vector<std::uint32_t> bottom;
    std::vector<std::uint32_t> top;
    for (std::uint32_t x = 0; x < n; ++x) {
        bottom.push_back(n - 1 - x);
        top.push_back(n + x);
    }
    mesh.add_face(bottom);
    mesh.add_face(top);
    for (std::uint32_t x = 0; x < n; ++x) {
        const std::uint32_t next = (x + 1) % n;
        mesh.add_face({x, next, n + next, n + x});
    }
    return mesh;
}

Mesh grid_with_holes(int n, int holes) {
    assert(holes >= 0);
    // Holes sit in a g x g layout of slots of w cells; each hole is a square block inside its
    // slot with at least one cell around it, so holes never touch each other or the border
    // and every vertex keeps a single fan.
    int g = 1;
    while (g * g < holes)
        ++g;
    const int w = n / g;
    assert(holes == 0 || w >= 3);
    const int size = std::max(1, (w - 1) / 2);
    auto in_hole = [&](int i, int j) {
        const int slot_i = i / w;
        const int slot_j = j / w;
        if (slot_i >= g || slot_j >= g || slot_j * g + slot_i >= holes)
            return false;
        const int a = i - slot_i * w - 1;
        const int b = j - slot_j * w - 1;
        return a >= 0 && a < size && b >= 0 && b < size;
    };
    return without_unused_vertices(quad_cells(n, n, [&](int i, int j) { return !in_hole(i, j); }));
}

Mesh several_components() {
    Mesh mesh;
    append(mesh, tetrahedron(), {0, 0, 0});
    append(mesh, quad_torus(8, 6), {4, 0, 0});
    append(mesh, large_polygon_prism(6), {0, 4, 0});
    append(mesh, triangle_sphere(1), {4, 4, 0});
    return mesh;
}

Mesh with_unused_vertices(Mesh mesh, int extra) {
    assert(extra >= 0);
    Vec3d low{0, 0, 0};
    Vec3d high{1, 1, 1};
    if (!mesh.positions.empty()) {
        low = high = mesh.positions[0];
        for (const Vec3d& p : mesh.positions) {
            for (int a = 0; a < 3; ++a) {
                low[a] = std::min(low[a], p[a]);
                high[a] = std::max(high[a], p[a]);
            }
        }
    }
    // Inside the bounding box, so they do not change the quantization grid.
    for (int e = 0; e < extra; ++e) {
        Vec3d p{};
        for (int a = 0; a < 3; ++a) {
            const double u = (signed_noise(static_cast<std::uint32_t>(3 * e + a), 91) + 1) / 2;
            p[a] = low[a] + (high[a] - low[a]) * u;
        }
        add_vertex(mesh, p);
    }
    return mesh;
}

Mesh tetrahedron() {
    Mesh mesh;
    mesh.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    mesh.add_face({0, 1, 2});
    mesh.add_face({1, 0, 3});
    mesh.add_face({0, 2, 3});
    mesh.add_face({2, 1, 3});
    return mesh;
}

Mesh single_polygon(int sides) {
    assert(sides >= 3);
    Mesh mesh;
    std::vector<std::uint32_t> face;
    for (int x = 0; x < sides; ++x) {
        const CosSin around = turn(x, sides);
        face.push_back(add_vertex(mesh, {around.c, around.s, 0}));
    }
    mesh.add_face(face);
    return mesh;
}

Mesh bumpy_sphere(int subdivisions, std::uint32_t seed) {
    Mesh mesh = triangle_sphere(subdivisions);
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        const double radius = 1 + 0.08 * signed_noise(static_cast<std::uint32_t>(v), seed);
        for (double& coordinate : mesh.positions[v])
            coordinate *= radius;
    }
    return mesh;
}

std::vector<NamedMesh> sample_meshes() {
    std::vector<NamedMesh> samples;
    samples.push_back({"torus", quad_torus(64, 24)});
    samples.push_back({"bumpy_sphere", bumpy_sphere(4, 2012)});
    samples.push_back({"mixed_degrees", mixed_degree_surface(40)});
    samples.push_back({"grid_with_holes", grid_with_holes(48, 9)});
    samples.push_back({"honeycomb", hexagon_torus(36, 16)});
    Mesh parts = several_components();
    append(parts, large_polygon_prism(32), {-4, 0, 0});
    append(parts, high_valence_fan(64), {-4, 4, 0});
    samples.push_back({"components", std::move(parts)});
    return samples;
}

std::vector<NamedMesh> large_meshes() {
    std::vector<NamedMesh> meshes;
    meshes.push_back({"bumpy_sphere_1m", bumpy_sphere(8, 2012)});
    meshes.push_back({"quad_torus_1m", quad_torus(1024, 1024)});
    return meshes;
}

std::vector<NamedMesh> test_families() {
    std::vector<NamedMesh> families;
    auto add = [&](std::string name, Mesh mesh) {
        families.push_back({std::move(name), std::move(mesh)});
    };
    add("quad_grid_1x1", quad_grid(1, 1));
    add("quad_grid_7x5", quad_grid(7, 5));
    add("quad_strip_12x1", quad_grid(12, 1));
    add("quad_torus_3x3", quad_torus(3, 3));
    add("quad_torus_16x8", quad_torus(16, 8));
    add("quad_sphere_5", quad_sphere(5));
    add("icosahedron", triangle_sphere(0));
    add("triangle_sphere_3", triangle_sphere(3));
    add("bumpy_sphere_3", bumpy_sphere(3, 7));
    add("hexagon_patch_1", hexagon_patch(1));
    add("hexagon_patch_5", hexagon_patch(5));
    add("hexagon_torus_10x6", hexagon_torus(10, 6));
    add("mixed_degree_12", mixed_degree_surface(12));
    add("mixed_degree_30", mixed_degree_surface(30));
    add("high_valence_3", high_valence_fan(3));
    add("high_valence_64", high_valence_fan(64));
    add("high_valence_257", high_valence_fan(257));
    add("prism_3", large_polygon_prism(3));
    add("prism_24", large_polygon_prism(24));
    add("prism_100", large_polygon_prism(100));
    add("grid_with_1_hole", grid_with_holes(10, 1));
    add("grid_with_4_holes", grid_with_holes(20, 4));
    add("grid_with_9_holes", grid_with_holes(33, 9));
    add("several_components", several_components());
    Mesh open_and_closed = quad_grid(4, 3);
    append(open_and_closed, triangle_sphere(1), {3, 0, 0});
    append(open_and_closed, single_polygon(7), {0, 3, 0});
    append(open_and_closed, grid_with_holes(10, 1), {3, 3, 0});
    add("open_and_closed_components", std::move(open_and_closed));
    add("unused_vertices_appended", with_unused_vertices(triangle_sphere(1), 5));
    add("unused_vertices_interleaved", interleave_unused_vertices(quad_torus(6, 4), 4, 7));
    add("tetrahedron", tetrahedron());
    add("single_triangle", single_polygon(3));
    add("single_quad", single_polygon(4));
    add("single_polygon_25", single_polygon(25));
    add("split_edges_quad_grid_6x4", split_edges(quad_grid(6, 4)));
    return families;
}

}  // namespace pmc::io::synthetic

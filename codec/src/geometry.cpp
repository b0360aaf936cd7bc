#include "geometry.hpp"

#include <cmath>

namespace pmc::codec {

std::int64_t round_to_int(double x) {
    return static_cast<std::int64_t>(std::floor(x + 0.5));
}

IVec3 face_barycentre(const HalfedgeMesh& mesh, Index f) {
    std::int64_t sum[3] = {0, 0, 0};
    std::int64_t count = 0;
    const Index h0 = mesh.face_halfedge(f);
    Index h = h0;
    do {
        const IVec3& p = mesh.position(mesh.to(h));
        for (int a = 0; a < 3; ++a)
            sum[a] += p[a];
        ++count;
        h = mesh.next(h);
    } while (h != h0);
    IVec3 b;
    for (int a = 0; a < 3; ++a)
        b[a] = static_cast<std::int32_t>(div_round(sum[a], count));
    return b;
}

IVec3 midpoint(const IVec3& a, const IVec3& b) {
    IVec3 m;
    for (int k = 0; k < 3; ++k) {
        m[k] = static_cast<std::int32_t>(
            div_round(static_cast<std::int64_t>(a[k]) + static_cast<std::int64_t>(b[k]), 2));
    }
    return m;
}

DVec3 newell_normal(const HalfedgeMesh& mesh, Index start) {
    DVec3 n{0, 0, 0};
    const Index h0 = start;
    Index h = h0;
    // Each edge's head is the next edge's tail, so every position is read once.
    DVec3 p = to_double(mesh.position(mesh.from(h0)));
    do {
        const DVec3 q = to_double(mesh.position(mesh.to(h)));
        n[0] += (p[1] - q[1]) * (p[2] + q[2]);
        n[1] += (p[2] - q[2]) * (p[0] + q[0]);
        n[2] += (p[0] - q[0]) * (p[1] + q[1]);
        p = q;
        h = mesh.next(h);
    } while (h != h0);
    return n;
}

namespace {

DVec3 vertex_laplacian(const HalfedgeMesh& mesh, Index v) {
    std::int64_t sum[3] = {0, 0, 0};
    std::int64_t valence = 0;
    const Index s0 = mesh.vertex_halfedge(v);
    Index s = s0;
    do {
        const IVec3& q = mesh.position(mesh.to(s));
        for (int a = 0; a < 3; ++a)
            sum[a] += q[a];
        ++valence;
        s = mesh.rotate(s);
    } while (s != s0);
    const IVec3& p = mesh.position(v);
    DVec3 l;
    for (int a = 0; a < 3; ++a)
        l[a] = static_cast<double>(sum[a] - valence * p[a]) / static_cast<double>(valence);
    return l;
}

}  // namespace

DVec3 average_laplacian(const HalfedgeMesh& mesh, Index start, LaplacianCache& cache) {
    DVec3 acc{0, 0, 0};
    double corners = 0;
    const Index h0 = start;
    Index h = h0;
    do {
        const Index v = mesh.to(h);
        if (!cache.known.contains(v)) {
            cache.value[v] = vertex_laplacian(mesh, v);
            cache.known.insert(v);
        }
        const DVec3& l = cache.value[v];
        for (int a = 0; a < 3; ++a)
            acc[a] += l[a];
        corners += 1;
        h = mesh.next(h);
    } while (h != h0);
    for (int a = 0; a < 3; ++a)
        acc[a] /= corners;
    return acc;
}

double face_area(const DVec3& n) {
    return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

double face_area(const HalfedgeMesh& mesh, Index start) {
    return face_area(newell_normal(mesh, start));
}

bool is_convex_face(const HalfedgeMesh& mesh, Index start) {
    if (mesh.next(mesh.next(mesh.next(start))) == start)
        return true;
    return is_convex_face(mesh, start, newell_normal(mesh, start));
}

bool is_convex_face(const HalfedgeMesh& mesh, Index start, const DVec3& n) {
    const Index h0 = start;
    if (mesh.next(mesh.next(mesh.next(h0))) == h0)
        return true;
    Index h = h0;
    // Corner (a, b, c) at b; the next corner's first edge is this one's second, so each
    // position is read and each edge vector formed once (the same values, so the same result).
    DVec3 b = to_double(mesh.position(mesh.to(h0)));
    const DVec3 a = to_double(mesh.position(mesh.from(h0)));
    DVec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    do {
        h = mesh.next(h);
        const DVec3 c = to_double(mesh.position(mesh.to(h)));
        const DVec3 w{c[0] - b[0], c[1] - b[1], c[2] - b[2]};
        const DVec3 x{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                      u[0] * w[1] - u[1] * w[0]};
        if (x[0] * n[0] + x[1] * n[1] + x[2] * n[2] < 0)
            return false;
        b = c;
        u = w;
    } while (h != h0);
    return true;
}

}  // namespace pmc::codec

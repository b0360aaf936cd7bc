#include "removal_cost.hpp"

#include <cmath>

namespace pmc::codec {

Quadric Quadric::plane(const DVec3& n, double d, double weight) {
    Quadric out;
    out.q = {weight * n[0] * n[0], weight * n[0] * n[1], weight * n[0] * n[2], weight * n[1] * n[1],
             weight * n[1] * n[2], weight * n[2] * n[2], weight * n[0] * d,    weight * n[1] * d,
             weight * n[2] * d,    weight * d * d};
    return out;
}

void Quadric::add(const Quadric& other, double scale) {
    for (std::size_t i = 0; i < q.size(); ++i)
        q[i] += scale * other.q[i];
}

double Quadric::evaluate(const DVec3& x) const {
    return q[0] * x[0] * x[0] + 2 * q[1] * x[0] * x[1] + 2 * q[2] * x[0] * x[2] +
           q[3] * x[1] * x[1] + 2 * q[4] * x[1] * x[2] + q[5] * x[2] * x[2] +
           2 * (q[6] * x[0] + q[7] * x[1] + q[8] * x[2]) + q[9];
}

void initial_quadrics(const HalfedgeMesh& mesh, Quadrics& quadrics) {
    quadrics.assign(mesh.vertex_slots(), Quadric{});
    for (Index f = 0; f < mesh.face_slots(); ++f) {
        if (!mesh.face_alive(f) || mesh.is_hole(f))
            continue;
        const Index h0 = mesh.face_halfedge(f);
        const DVec3 n = newell_normal(mesh, h0);
        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(len > 0))
            continue;
        DVec3 centre{0, 0, 0};
        double corners = 0;
        Index h = h0;
        do {
            const DVec3 p = to_double(mesh.position(mesh.to(h)));
            for (int k = 0; k < 3; ++k)
                centre[k] += p[k];
            corners += 1;
            h = mesh.next(h);
        } while (h != h0);
        const DVec3 unit{n[0] / len, n[1] / len, n[2] / len};
        const double d =
            -(unit[0] * centre[0] + unit[1] * centre[1] + unit[2] * centre[2]) / corners;
        // The face's area (|n| / 2) shared among its corners.
        const Quadric share = Quadric::plane(unit, d, 0.5 * len / corners);
        h = h0;
        do {
            quadrics[mesh.to(h)].add(share);
            h = mesh.next(h);
        } while (h != h0);
        // Boundary constraints along this face's edges on a hole.
        h = h0;
        do {
            if (mesh.is_hole(mesh.face(mesh.twin(h)))) {
                const DVec3 p = to_double(mesh.position(mesh.from(h)));
                const DVec3 q = to_double(mesh.position(mesh.to(h)));
                const DVec3 e{q[0] - p[0], q[1] - p[1], q[2] - p[2]};
                const DVec3 m{e[1] * unit[2] - e[2] * unit[1], e[2] * unit[0] - e[0] * unit[2],
                              e[0] * unit[1] - e[1] * unit[0]};
                const double m_len = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
                if (m_len > 0) {
                    const DVec3 side{m[0] / m_len, m[1] / m_len, m[2] / m_len};
                    const double side_d = -(side[0] * p[0] + side[1] * p[1] + side[2] * p[2]);
                    const double length2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
                    const Quadric edge = Quadric::plane(side, side_d, length2);
                    quadrics[mesh.from(h)].add(edge);
                    quadrics[mesh.to(h)].add(edge);
                }
            }
            h = mesh.next(h);
        } while (h != h0);
    }
}

double boundary_removal_cost(const HalfedgeMesh& mesh, Index v, Index a, Index b,
                             const Quadrics& quadrics) {
    const DVec3 x = to_double(mesh.position(v));
    const DVec3 p = to_double(mesh.position(a));
    const DVec3 q = to_double(mesh.position(b));
    const DVec3 e{q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    const double length2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    double t = 0.5;
    if (length2 > 0) {
        t = ((x[0] - p[0]) * e[0] + (x[1] - p[1]) * e[1] + (x[2] - p[2]) * e[2]) / length2;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
    }
    return quadrics[v].evaluate({p[0] + t * e[0], p[1] + t * e[1], p[2] + t * e[2]});
}

double removal_cost(const HalfedgeMesh& mesh, Index v, std::span<const Index> border,
                    const Quadrics& quadrics) {
    DVec3 n{0, 0, 0}, b{0, 0, 0};
    DVec3 p = to_double(mesh.position(border.back()));
    for (const Index a : border) {
        const DVec3 q = to_double(mesh.position(a));
        n[0] += (p[1] - q[1]) * (p[2] + q[2]);
        n[1] += (p[2] - q[2]) * (p[0] + q[0]);
        n[2] += (p[0] - q[0]) * (p[1] + q[1]);
        for (int k = 0; k < 3; ++k)
            b[k] += q[k];
        p = q;
    }
    const double count = static_cast<double>(border.size());
    for (int k = 0; k < 3; ++k)
        b[k] /= count;
    const double len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (!(len2 > 0))
        return quadrics[v].evaluate(b);
    const DVec3 x = to_double(mesh.position(v));
    const double height =
        ((x[0] - b[0]) * n[0] + (x[1] - b[1]) * n[1] + (x[2] - b[2]) * n[2]) / len2;
    const DVec3 foot{x[0] - height * n[0], x[1] - height * n[1], x[2] - height * n[2]};
    return quadrics[v].evaluate(foot);
}

void hand_on_quadric(Index v, std::span<const Index> border, Quadrics& quadrics) {
    const Quadric q = quadrics[v];
    const double share = 1.0 / static_cast<double>(border.size());
    for (const Index a : border)
        quadrics[a].add(q, share);
    quadrics[v] = Quadric{};
}

}  // namespace pmc::codec

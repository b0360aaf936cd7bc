#include "frenet.hpp"

#include <cmath>

namespace pmc::codec {
namespace {

PlanarRotation planar(double c, double s) {
    PlanarRotation r;
    if (c < 0) {
        r.half_turn = true;
        c = -c;
        s = -s;
    }
    r.sine = s;
    r.tan_half = s / (1.0 + c);
    return r;
}

std::int64_t shear(double k, std::int64_t v) {
    return round_to_int(k * static_cast<double>(v));
}

// (x, y) -> rotated (x, y), exactly invertible.
void forward(const PlanarRotation& r, std::int64_t& x, std::int64_t& y) {
    if (r.half_turn) {
        x = -x;
        y = -y;
    }
    x -= shear(r.tan_half, y);
    y += shear(r.sine, x);
    x -= shear(r.tan_half, y);
}

void inverse(const PlanarRotation& r, std::int64_t& x, std::int64_t& y) {
    x += shear(r.tan_half, y);
    y -= shear(r.sine, x);
    x += shear(r.tan_half, y);
    if (r.half_turn) {
        x = -x;
        y = -y;
    }
}

}  // namespace

IntegerRotation frame_rotation(const DVec3& edge, const DVec3& normal) {
    IntegerRotation identity;
    const double nn = normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2];
    if (!(nn > 0))
        return identity;
    const double inv_n = 1.0 / std::sqrt(nn);
    const DVec3 n{normal[0] * inv_n, normal[1] * inv_n, normal[2] * inv_n};
    const double en = edge[0] * n[0] + edge[1] * n[1] + edge[2] * n[2];
    DVec3 t1{edge[0] - en * n[0], edge[1] - en * n[1], edge[2] - en * n[2]};
    const double tt = t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2];
    const double ee = edge[0] * edge[0] + edge[1] * edge[1] + edge[2] * edge[2];
    if (!(tt > 1e-12 * ee) || !(ee > 0))
        return identity;
    const double inv_t = 1.0 / std::sqrt(tt);
    for (double& c : t1)
        c *= inv_t;
    const DVec3 t2{n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2],
                   n[0] * t1[1] - n[1] * t1[0]};
    // R = Rz(a) Ry(b) Rx(g) with rows t1, t2, n:
    //   first column (cos a cos b, sin a cos b, -sin b); R21 = cos b sin g, R22 = cos b cos g.
    const double r00 = t1[0], r10 = t2[0], r20 = n[0];
    const double r21 = n[1], r22 = n[2], r11 = t2[1], r12 = t2[2];
    const double cb = std::sqrt(r00 * r00 + r10 * r10);
    const double sb = -r20;
    double ca, sa, cg, sg;
    if (cb > 1e-9) {
        ca = r00 / cb;
        sa = r10 / cb;
        cg = r22 / cb;
        sg = r21 / cb;
    } else {
        // Gimbal lock: choose a = 0, then R = Ry(b) Rx(g) and row 1 is (0, cos g, -sin g).
        ca = 1;
        sa = 0;
        cg = r11;
        sg = -r12;
    }
    IntegerRotation r;
    r.steps[0] = planar(cg, sg);
    r.steps[1] = planar(cb, sb);
    r.steps[2] = planar(ca, sa);
    return r;
}

IntegerRotation patch_rotation(const HalfedgeMesh& mesh, Index gate, const DVec3& newell) {
    const DVec3 a = to_double(mesh.position(mesh.from(gate)));
    const DVec3 b = to_double(mesh.position(mesh.to(gate)));
    return frame_rotation({b[0] - a[0], b[1] - a[1], b[2] - a[2]}, newell);
}

IVec3 rotate_to_local(const IntegerRotation& r, const IVec3& world) {
    std::int64_t x = world[0], y = world[1], z = world[2];
    forward(r.steps[0], y, z);
    forward(r.steps[1], z, x);
    forward(r.steps[2], x, y);
    return {static_cast<std::int32_t>(x), static_cast<std::int32_t>(y),
            static_cast<std::int32_t>(z)};
}

IVec3 rotate_to_world(const IntegerRotation& r, const IVec3& local) {
    std::int64_t x = local[0], y = local[1], z = local[2];
    inverse(r.steps[2], x, y);
    inverse(r.steps[1], z, x);
    inverse(r.steps[0], y, z);
    return {static_cast<std::int32_t>(x), static_cast<std::int32_t>(y),
            static_cast<std::int32_t>(z)};
}

}  // namespace pmc::codec

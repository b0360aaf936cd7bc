#pragma once
// The local Frenet frame of a patch (Section 3.1.2, Figure 7) and an exact integer-to-integer
// rotation into it. t1 follows the gate edge, n is the patch's Newell normal, t2 = n x t1.
// The rotation is factored into three planar rotations (about x, then y, then z); each planar
// rotation is three lifting shears with tan(theta/2) = s / (1 + c) and sin(theta), each shear
// rounded to an integer. Every shear is invertible on integers whatever its coefficient, so the
// whole map is a bijection on integer vectors. Only + - * / sqrt and floor are used: no libm
// trigonometry, so the decoder's frames match the encoder's bit for bit on every platform.

#include <array>

#include "geometry.hpp"
#include "halfedge_mesh.hpp"

namespace pmc::codec {

struct PlanarRotation {
    double tan_half = 0;  // tan(theta / 2) after the optional half-turn
    double sine = 0;
    bool half_turn = false;  // rotate by pi first (keeps |tan_half| <= 1)
};

struct IntegerRotation {
    std::array<PlanarRotation, 3> steps;  // about x (y,z), about y (z,x), about z (x,y)
};

// Frame rows (t1, t2, n) -> its integer rotation. A degenerate frame (zero normal, gate edge
// along the normal) gives the identity.
IntegerRotation frame_rotation(const DVec3& edge, const DVec3& normal);

// Rotation for the face entered through `gate` (a halfedge of that face), given the face's
// newell_normal(mesh, gate).
IntegerRotation patch_rotation(const HalfedgeMesh& mesh, Index gate, const DVec3& newell);

// world -> local (t1, t2, n components) and its exact inverse.
IVec3 rotate_to_local(const IntegerRotation& r, const IVec3& world);
IVec3 rotate_to_world(const IntegerRotation& r, const IVec3& local);

}  // namespace pmc::codec

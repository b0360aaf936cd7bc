#pragma once
// Polygons as triangles, the way a user renders a LOD: every LOD before the last is made of
// polygons that are neither planar nor convex, and how they are split decides how far the
// rendered surface lies from the original.
//
// Triangulation::surface follows the surface: among the triangulations of a polygon it picks
// the one that bends least, summing over its edges length * sin(theta / 2), theta the angle
// between the normals of the two triangles at an inner diagonal, or between a triangle and the
// face across a polygon edge (|n1 - n2| / 2 for unit normals, so no trigonometry), plus a small
// share of each diagonal's length to prefer short diagonals where the polygon is flat. The
// faces across matter: a polygon folded along a crease bends less across a diagonal that cuts
// the fold's corner off, but only the split along the crease leaves every triangle in the
// plane of the faces beside it. A planar concave polygon gets a valid triangulation (a
// triangle outside it bends by 180 degrees). Found by dynamic programming over the polygon's chords
// (Liepa's hole-filling scheme: each sub-polygon keeps its best apex, and a triangle's bending is
// charged against the best apexes of the two sub-polygons it joins), O(d^3) for a polygon of degree
// d up to k_max_surface_degree; larger polygons fall back to the fan. Triangulation::fan splits
// every polygon into (c0, ck, ck+1), as a renderer's triangle fan.
//
// Deterministic: only + - * / and sqrt, in a fixed order, and the result does not depend on
// which corner the polygon's cycle starts at (the cycle is read from its corner with the
// smallest position, lexicographically) unless two of its corners share a position. The
// encoder measures its LODs with the same code, so the distortion it stores is that of the
// triangles `pmc decode --triangulate` writes.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "pmc/codec/mesh.hpp"

namespace pmc::codec {

enum class Triangulation { fan, surface };

inline constexpr std::size_t k_max_surface_degree = 64;

// Appends the triangles of one polygon (corner indices into `positions`, 3 per triangle, each
// oriented as the polygon) to `triangles`. A polygon of degree d gives d - 2 triangles.
// `outside_normals`, empty or one per corner: the unit normal of the face across the edge from
// that corner to the next (a zero vector where there is none or it is unknown).
void triangulate_polygon(std::span<const Vec3d> positions, std::span<const std::uint32_t> corners,
                         Triangulation rule, std::vector<std::uint32_t>& triangles,
                         std::span<const Vec3d> outside_normals = {});

// The mesh with every face triangulated; positions, lines and points unchanged, faces in
// order (face f's triangles follow those of face f - 1; a face of fewer than 3 vertices has
// none). The faces across each polygon's edges are found by
// their shared vertex pairs (an edge used by more than two faces counts as having none), their
// normals by Newell's method. Work: O(corners * valence + sum of d^3 over polygons).
Mesh triangulate(const Mesh& mesh, Triangulation rule);

// The same for meshes one after the other, keeping its working memory from one to the next
// (the encoder triangulates every LOD it measures). Not thread-safe; one per thread.
class Triangulator {
  public:
    Triangulator();
    ~Triangulator();
    Triangulator(const Triangulator&) = delete;
    Triangulator& operator=(const Triangulator&) = delete;

    // The triangles of every face of `mesh`, 3 corner indices each, as triangulate() makes
    // them, into `triangles` (replaced).
    void run(const Mesh& mesh, Triangulation rule, std::vector<std::uint32_t>& triangles);

  private:
    struct Scratch;
    std::unique_ptr<Scratch> m_scratch;
};

}  // namespace pmc::codec

#pragma once
// Synthetic meshes: the families the tests round-trip and `pmc sample` writes. All but
// odd_meshes() are valid 2-manifolds (see validate.hpp), consistently oriented outward,
// deterministic for given parameters, and made by the project itself (no third-party mesh data is
// shipped).

#include <cstdint>
#include <string>
#include <vector>

#include "pmc/codec/mesh.hpp"

namespace pmc::io::synthetic {

Mesh quad_grid(int nx, int ny);                   // open planar grid of quads
Mesh quad_torus(int nu, int nv);                  // closed torus of quads
Mesh triangle_sphere(int subdivisions);           // subdivided icosahedron
Mesh hexagon_patch(int rings);                    // open surface of hexagons (+ border)
Mesh mixed_degree_surface(int n);                 // closed surface, degrees 3..8 mixed
Mesh high_valence_fan(int valence);               // a cone with one vertex of given valence
Mesh large_polygon_prism(int sides);              // prism: two sides-gons + quads (20+)
Mesh grid_with_holes(int n, int holes);           // quad grid with square holes cut out
Mesh several_components();                        // a few disjoint closed components
Mesh with_unused_vertices(Mesh mesh, int extra);  // appends vertices no face uses
// Every edge split at its midpoint, each face's degree doubled: the new vertices have two edges
// each (inside, between two faces; on a border, in one face beside the hole).
Mesh split_edges(const Mesh& mesh);
Mesh tetrahedron();
Mesh single_polygon(int sides);                           // one open face
Mesh bumpy_sphere(int subdivisions, std::uint32_t seed);  // sphere with deterministic noise

struct NamedMesh {
    std::string name;
    Mesh mesh;
};

// The sample archive of the README: a few varied polygon meshes (quads, triangles, mixed
// degrees, one with holes, several components).
std::vector<NamedMesh> sample_meshes();

// Meshes of a million faces and more (`pmc sample --large`), for measuring speed with
// `pmc bench`: a noisy triangle sphere (1,310,720 faces) and a quad torus (1,048,576 faces).
std::vector<NamedMesh> large_meshes();

// Every family at small sizes, for round-trip tests.
std::vector<NamedMesh> test_families();

// Meshes that are not 2-manifold surfaces but are what files hold (odd_meshes.cpp), each one
// case the codec's cut and restore must carry exactly: bow-tie vertices, edges of 3 and 4
// faces, a Mobius strip, inconsistent orientation, duplicate faces, faces of 0, 1 and 2
// vertices and faces that repeat a vertex, lines and points, and a sphere with all of them.
std::vector<NamedMesh> odd_meshes();

// One valid 2-manifold (100 to 2000 faces) per attribute kind, deterministic, named after the
// kind (attribute_meshes.cpp): "vertex_colours" (u8 RGBA), "face_colours" (u8 RGB, 8 regions),
// "vertex_normals" (unit, f32), "uv_seams" (a box unwrapped into 6 charts: corner texcoords
// whose rows differ across the box's edges), "flat_normals" (corner normals, one row per
// face), "custom_properties" (f32 vertex scalar "confidence", i32 face scalar "face_type"),
// "materials_and_groups" (usemtl, g and s labels over several regions, the first faces with no
// group), "metadata" (mtllib, comment and obj_info lines), and "everything" with all of them
// but the flat normals. Attribute and component names are those the PLY reader gives, so a
// PLY round trip gives the mesh back as it is.
std::vector<NamedMesh> attribute_meshes();

}  // namespace pmc::io::synthetic

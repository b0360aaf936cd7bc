#include "rd_ladder.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cmath>
#include <span>
#include <string>

#include "pmc/codec/triangulate.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/storage/draco_baseline.hpp"

namespace pmc::cli {
namespace {

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// The input's polygons over the vertices they use, renumbered densely.
Mesh used_polygons(const Mesh& input) {
    Mesh out;
    std::vector<std::uint32_t> renumber(input.vertex_count(), UINT32_MAX);
    std::vector<std::uint32_t> face;
    for (std::size_t f = 0; f < input.face_count(); ++f) {
        face.clear();
        for (const std::uint32_t v : input.face(f)) {
            if (renumber[v] == UINT32_MAX) {
                renumber[v] = static_cast<std::uint32_t>(out.positions.size());
                out.positions.push_back(input.positions[v]);
            }
            face.push_back(renumber[v]);
        }
        out.add_face(face);
    }
    return out;
}

// Whether none of the triangles' edges inside the polygon exists in `mesh` already (OpenMesh
// refuses a triangle on an edge that has two faces).
bool diagonals_are_new(const TriMesh& mesh, const std::vector<TriMesh::VertexHandle>& handles,
                       std::span<const std::uint32_t> polygon,
                       std::span<const std::uint32_t> triangles) {
    auto on_polygon = [&](std::uint32_t a, std::uint32_t b) {
        for (std::size_t i = 0; i < polygon.size(); ++i) {
            const std::uint32_t p = polygon[i], q = polygon[(i + 1) % polygon.size()];
            if ((p == a && q == b) || (p == b && q == a))
                return true;
        }
        return false;
    };
    for (std::size_t t = 0; t < triangles.size(); t += 3) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = triangles[t + k], b = triangles[t + (k + 1) % 3];
            if (!on_polygon(a, b) && mesh.find_halfedge(handles[a], handles[b]).is_valid())
                return false;
        }
    }
    return true;
}

// The polygons as OpenMesh triangles, each split along the surface (triangulate.hpp), or where
// that would repeat an edge that exists already, as a fan from the first corner that does not.
Result<TriMesh> to_openmesh(const Mesh& mesh) {
    TriMesh out;
    std::vector<TriMesh::VertexHandle> handles;
    handles.reserve(mesh.vertex_count());
    for (const Vec3d& p : mesh.positions)
        handles.push_back(out.add_vertex(TriMesh::Point(float(p[0]), float(p[1]), float(p[2]))));
    std::size_t refused = 0;
    std::vector<std::uint32_t> triangles, rotated;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        triangles.clear();
        codec::triangulate_polygon(mesh.positions, face, codec::Triangulation::surface, triangles);
        for (std::size_t start = 0;
             start < face.size() && !diagonals_are_new(out, handles, face, triangles); ++start) {
            rotated.assign(face.begin() + start, face.end());
            rotated.insert(rotated.end(), face.begin(), face.begin() + start);
            triangles.clear();
            codec::triangulate_polygon(mesh.positions, rotated, codec::Triangulation::fan,
                                       triangles);
        }
        for (std::size_t t = 0; t < triangles.size(); t += 3) {
            if (!out.add_face(handles[triangles[t]], handles[triangles[t + 1]],
                              handles[triangles[t + 2]])
                     .is_valid())
                ++refused;
        }
    }
    if (refused > 0) {
        return make_error(ErrorCode::internal,
                          "OpenMesh refused " + std::to_string(refused) + " of the triangles");
    }
    return out;
}

Mesh from_openmesh(const TriMesh& mesh) {
    Mesh out;
    std::vector<std::uint32_t> renumber(mesh.n_vertices(), UINT32_MAX);
    for (const auto f : mesh.faces()) {
        if (mesh.status(f).deleted())
            continue;
        std::uint32_t corners[3];
        int k = 0;
        for (const auto v : mesh.fv_range(f)) {
            std::uint32_t& id = renumber[static_cast<std::size_t>(v.idx())];
            if (id == UINT32_MAX) {
                id = static_cast<std::uint32_t>(out.positions.size());
                const TriMesh::Point& p = mesh.point(v);
                out.positions.push_back({p[0], p[1], p[2]});
            }
            corners[k++] = id;
        }
        out.add_face({corners[0], corners[1], corners[2]});
    }
    return out;
}

Result<Mesh> simplify(const Mesh& polygons, std::size_t target_vertices) {
    PMC_TRY_ASSIGN(TriMesh mesh, to_openmesh(polygons));
    mesh.request_face_normals();  // the normal-flip guard compares them
    mesh.update_face_normals();
    OpenMesh::Decimater::DecimaterT<TriMesh> decimater(mesh);
    OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<TriMesh>::Handle normal_flipping;
    decimater.add(quadric);
    decimater.add(normal_flipping);
    decimater.module(quadric).unset_max_err();
    if (!decimater.initialize())
        return make_error(ErrorCode::internal, "OpenMesh's decimater did not initialize");
    decimater.decimate_to(target_vertices);
    return from_openmesh(mesh);
}

}  // namespace

Result<std::vector<LadderRung>> build_ladder(const Mesh& input, int bits, int draco_level,
                                             const codec::DistanceOptions& distance) {
    if (input.face_count() == 0)
        return make_error(ErrorCode::invalid_argument, "a ladder of a mesh without faces");
    // OpenMesh's halfedge mesh cannot hold such a mesh (it refuses some faces and complains on
    // stderr), so the ladder is not tried: pmc itself archives it through its restore LOD.
    if (Status surface = validate_mesh(input); !surface.ok()) {
        return make_error(ErrorCode::non_manifold,
                          "the ladder's decimater (OpenMesh) takes 2-manifold surfaces only: " +
                              surface.error().message);
    }
    const Mesh polygons = used_polygons(input);
    std::vector<LadderRung> rungs;
    for (const double fraction : k_ladder_fractions) {
        const auto target = static_cast<std::size_t>(
            std::llround(fraction * static_cast<double>(polygons.vertex_count())));
        if (target < 4)
            continue;
        // The full mesh goes through OpenMesh too, so every rung is triangulated alike.
        PMC_TRY_ASSIGN(Mesh level,
                       simplify(polygons, fraction < 1.0 ? target : polygons.vertex_count()));
        PMC_TRY_ASSIGN(storage::DracoRoundTrip trip,
                       storage::draco_round_trip(level, bits, draco_level));
        LadderRung rung;
        rung.fraction = fraction;
        rung.vertices = level.vertex_count();
        rung.faces = level.face_count();
        rung.bytes = trip.size.bytes;
        rung.distance = codec::surface_distance(input, trip.decoded, distance);
        rungs.push_back(rung);
    }
    return rungs;
}

}  // namespace pmc::cli

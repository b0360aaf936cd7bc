// Attributes and metadata through the readers and writers (mesh_file.hpp): the synthetic
// attribute meshes round-trip through every writer that can hold them (PLY all of it, OBJ and
// OFF what they can, with not_written() naming the rest), the attribute corpus reads with the
// attributes its MANIFEST.tsv lists (PMC_CORPUS_ATTRIBUTES_DIR; skipped when unset), and bad
// attribute values are errors naming the file, the element and the problem.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "mesh_compare.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::io {
namespace {

using test::AttributeNames;
using test::fails_with;
using test::same_mesh_bits;

Mesh read_back(const Mesh& mesh, MeshFormat format, PlyEncoding encoding = PlyEncoding::ascii) {
    WriteOptions options;
    options.ply_encoding = encoding;
    const std::string name = std::string("back.") + format_name(format);
    Result<Mesh> back = parse_mesh(format_mesh(mesh, format, options), format, name);
    EXPECT_TRUE(back.ok()) << back.error().message;
    return back.ok() ? std::move(*back) : Mesh{};
}

const MeshAttribute* find(const Mesh& mesh, AttributeMeaning meaning, AttributeScope scope) {
    for (const MeshAttribute& a : mesh.attributes) {
        if (a.meaning == meaning && a.scope == scope)
            return &a;
    }
    return nullptr;
}

TEST(AttributeMeshes, AreSmallValidDeterministicManifoldsWithTheirKind) {
    const std::vector<synthetic::NamedMesh> meshes = synthetic::attribute_meshes();
    const std::vector<synthetic::NamedMesh> again = synthetic::attribute_meshes();
    ASSERT_EQ(meshes.size(), 9u);
    for (std::size_t k = 0; k < meshes.size(); ++k) {
        const Mesh& mesh = meshes[k].mesh;
        SCOPED_TRACE(meshes[k].name);
        EXPECT_TRUE(test::is_valid_manifold(mesh));
        EXPECT_GE(mesh.face_count(), 100u);
        EXPECT_LE(mesh.face_count(), 2000u);
        EXPECT_TRUE(same_mesh_bits(mesh, again[k].mesh));
        for (const MeshAttribute& a : mesh.attributes) {
            const std::size_t rows = a.scope == AttributeScope::vertex ? mesh.vertex_count()
                                     : a.scope == AttributeScope::face ? mesh.face_count()
                                                                       : a.rows();
            EXPECT_EQ(a.values.size(), rows * a.components) << a.name;
            if (a.scope == AttributeScope::corner)
                EXPECT_EQ(a.corners.size(), mesh.face_indices.size()) << a.name;
        }
    }
    // The seams are real: some vertex has corners with different texture coordinates.
    const Mesh& box = meshes[3].mesh;
    const MeshAttribute& uv = box.attributes.at(0);
    std::vector<std::set<std::vector<double>>> uvs_of(box.vertex_count());
    for (std::size_t c = 0; c < box.face_indices.size(); ++c)
        uvs_of[box.face_indices[c]].insert(test::corner_values(uv, c));
    std::size_t seam_vertices = 0;
    for (const auto& uvs : uvs_of)
        seam_vertices += uvs.size() > 1 ? 1 : 0;
    EXPECT_GT(seam_vertices, 0u);
    // Several regions of each label, and faces before the first group have none.
    const Mesh& labelled = meshes[6].mesh;
    for (const MeshAttribute& label : labelled.attributes) {
        const std::set<double> used(label.values.begin(), label.values.end());
        EXPECT_GE(used.size(), 2u) << label.name;
    }
    EXPECT_EQ(labelled.attributes.at(1).values.front(), -1.0);
}

TEST(AttributeRoundTrip, PlyKeepsEverythingInEveryEncoding) {
    for (const synthetic::NamedMesh& named : synthetic::attribute_meshes()) {
        SCOPED_TRACE(named.name);
        EXPECT_EQ(not_written(named.mesh, MeshFormat::ply), NotKept{});
        for (const PlyEncoding encoding : {PlyEncoding::ascii, PlyEncoding::binary_little_endian,
                                           PlyEncoding::binary_big_endian}) {
            EXPECT_TRUE(
                same_mesh_bits(named.mesh, read_back(named.mesh, MeshFormat::ply, encoding)));
        }
    }
}

// What the OBJ reader gives back of a mesh the OBJ writer wrote: the first vertex colour
// (as scaled floats, no alpha), texture coordinate and normal (per corner), the usemtl g o s
// labels, the mtllib lines.
Mesh obj_view(const Mesh& mesh) {
    Mesh view = test::geometry_of(mesh);
    const auto copy = [&](AttributeMeaning meaning, const char* name) {
        const MeshAttribute* a = find(mesh, meaning, AttributeScope::corner);
        if (a == nullptr)
            a = find(mesh, meaning, AttributeScope::vertex);
        if (a == nullptr)
            return;
        MeshAttribute corner = *a;
        corner.name = name;
        corner.component_names.clear();
        corner.scope = AttributeScope::corner;
        if (a->scope == AttributeScope::vertex)
            corner.corners = mesh.face_indices;
        view.attributes.push_back(std::move(corner));
    };
    if (const MeshAttribute* c = find(mesh, AttributeMeaning::colour, AttributeScope::vertex)) {
        MeshAttribute colour = *c;
        colour.name = "v colour";
        colour.type = ScalarType::f32;
        colour.components = 3;
        colour.component_names.clear();
        colour.values.clear();
        for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
            for (std::size_t k = 0; k < 3; ++k)
                colour.values.push_back(
                    static_cast<float>(static_cast<float>(c->row(v)[k] / 255.0)));
        }
        view.attributes.push_back(std::move(colour));
    }
    copy(AttributeMeaning::texcoord, "vt");
    copy(AttributeMeaning::normal, "vn");
    for (const char* keyword : {"usemtl", "g", "o", "s"}) {
        for (const MeshAttribute& a : mesh.attributes) {
            if (a.meaning == AttributeMeaning::label && a.name == keyword)
                view.attributes.push_back(a);
        }
    }
    for (const MetadataLine& line : mesh.metadata) {
        if (line.keyword == "mtllib")
            view.metadata.push_back(line);
    }
    return view;
}

NotKept not_written_by(const std::string& mesh, MeshFormat format) {
    for (const synthetic::NamedMesh& named : synthetic::attribute_meshes()) {
        if (named.name == mesh)
            return not_written(named.mesh, format);
    }
    ADD_FAILURE() << "no attribute mesh " << mesh;
    return {};
}

TEST(AttributeRoundTrip, ObjKeepsWhatItCanHoldAndNamesTheRest) {
    for (const synthetic::NamedMesh& named : synthetic::attribute_meshes()) {
        SCOPED_TRACE(named.name);
        const Mesh expected = obj_view(named.mesh);
        const Mesh back = read_back(named.mesh, MeshFormat::obj);
        EXPECT_TRUE(same_mesh_bits(expected, back, AttributeNames::ignore));
        EXPECT_EQ(back.metadata, expected.metadata);
    }
    EXPECT_EQ(not_written_by("uv_seams", MeshFormat::obj), NotKept{});
    EXPECT_EQ(not_written_by("flat_normals", MeshFormat::obj), NotKept{});
    EXPECT_EQ(not_written_by("materials_and_groups", MeshFormat::obj), NotKept{});
    EXPECT_EQ(not_written_by("vertex_colours", MeshFormat::obj),
              (NotKept{"OBJ colours are floats (colour: uchar written scaled to 0..1)",
                       "OBJ colours have no alpha (colour: alpha dropped)"}));
    EXPECT_EQ(not_written_by("vertex_normals", MeshFormat::obj),
              NotKept{"OBJ holds normal per corner (one row per vertex)"});
    EXPECT_EQ(not_written_by("custom_properties", MeshFormat::obj),
              (NotKept{"OBJ cannot hold confidence (scalar, vertex; dropped)",
                       "OBJ cannot hold face_type (scalar, face; dropped)"}));
    EXPECT_EQ(not_written_by("metadata", MeshFormat::obj),
              NotKept{"OBJ keeps only mtllib metadata lines (2 lines dropped)"});
}

// What the OFF reader gives back: the first vertex normal and colour and the first face
// colour; colours are u8 when every value is an integer 0..255, else f32.
Mesh off_view(const Mesh& mesh) {
    Mesh view = test::geometry_of(mesh);
    for (const auto& [meaning, scope] :
         {std::pair{AttributeMeaning::normal, AttributeScope::vertex},
          std::pair{AttributeMeaning::colour, AttributeScope::vertex},
          std::pair{AttributeMeaning::colour, AttributeScope::face}}) {
        if (const MeshAttribute* a = find(mesh, meaning, scope))
            view.attributes.push_back(*a);
    }
    return view;
}

TEST(AttributeRoundTrip, OffKeepsColoursAndNormalsAndNamesTheRest) {
    for (const synthetic::NamedMesh& named : synthetic::attribute_meshes()) {
        SCOPED_TRACE(named.name);
        EXPECT_TRUE(same_mesh_bits(off_view(named.mesh), read_back(named.mesh, MeshFormat::off),
                                   AttributeNames::ignore));
    }
    for (const char* kept : {"vertex_colours", "face_colours", "vertex_normals"})
        EXPECT_EQ(not_written_by(kept, MeshFormat::off), NotKept{}) << kept;
    EXPECT_EQ(not_written_by("uv_seams", MeshFormat::off),
              NotKept{"OFF cannot hold texcoord (texcoord, corner; dropped)"});
    EXPECT_EQ(not_written_by("metadata", MeshFormat::off),
              NotKept{"OFF cannot hold metadata lines (3 lines dropped)"});
}

TEST(AttributeRoundTrip, ObjToObjKeepsTablesRowsAndLabelsAsTheyAre) {
    const std::string text =
        "mtllib a.mtl\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 0 0.5 0.5 0.5\n"
        "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nusemtl red\ng a b\n"
        "f 2/2/1 4/1/1 3/3/1\nusemtl blue\nf 1 2 4\nusemtl red\nf 1 3 4\n";
    const Result<MeshContents> read = parse_mesh_contents(text, MeshFormat::obj, "a.obj");
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_EQ(read->not_kept, NotKept{});
    const Mesh& mesh = read->mesh;
    ASSERT_EQ(mesh.attributes.size(), 5u);
    EXPECT_EQ(mesh.attributes[0].name, "v colour");
    const MeshAttribute& vt = mesh.attributes[1];
    EXPECT_EQ(vt.rows(), 3u);
    const std::uint32_t none = MeshAttribute::k_no_row;
    EXPECT_EQ(vt.corners,
              (std::vector<std::uint32_t>{0, 1, 2, 1, 0, 2, none, none, none, none, none, none}));
    const MeshAttribute& usemtl = mesh.attributes[3];
    EXPECT_EQ(usemtl.labels, (std::vector<std::string>{"red", "blue"}));
    EXPECT_EQ(usemtl.values, (std::vector<double>{-1, 0, 1, 0}));
    EXPECT_EQ(mesh.attributes[4].labels, std::vector<std::string>{"a b"});
    EXPECT_EQ(mesh.metadata, (std::vector<MetadataLine>{{"mtllib", "a.mtl"}}));
    EXPECT_EQ(not_written(mesh, MeshFormat::obj), NotKept{});
    const Mesh back = read_back(mesh, MeshFormat::obj);
    EXPECT_TRUE(same_mesh_bits(mesh, back));
    EXPECT_EQ(back.attributes[1].values, vt.values);  // the table itself, not only per corner
    // And through PLY, names aside (PLY calls them colour, texcoord, ...).
    EXPECT_TRUE(same_mesh_bits(mesh, read_back(mesh, MeshFormat::ply), AttributeNames::ignore));
}

TEST(AttributeRoundTrip, PlyCornersWithoutRowsAndUniqueNamesAreReported) {
    Mesh mesh = synthetic::tetrahedron();
    MeshAttribute uv;
    uv.name = "texcoord";
    uv.meaning = AttributeMeaning::texcoord;
    uv.scope = AttributeScope::corner;
    uv.components = 2;
    uv.values = {0, 0, 1, 0, 0, 1};
    uv.corners.assign(mesh.face_indices.size(), MeshAttribute::k_no_row);
    uv.corners[0] = 0;  // face 0: one corner of three has a row
    uv.corners[3] = 0;  // face 1: all three have one
    uv.corners[4] = 1;
    uv.corners[5] = 2;
    mesh.attributes.push_back(uv);
    EXPECT_EQ(not_written(mesh, MeshFormat::ply),
              NotKept{"PLY cannot hold a corner without a row in a face whose other corners have "
                      "one (2 corners of texcoord written as zeros)"});
    mesh.attributes[0].corners[0] = MeshAttribute::k_no_row;
    EXPECT_EQ(not_written(mesh, MeshFormat::ply), NotKept{});
    EXPECT_TRUE(same_mesh_bits(mesh, read_back(mesh, MeshFormat::ply)));
    MeshAttribute x;
    x.name = "x";
    x.values.assign(mesh.vertex_count(), 1.0);
    mesh.attributes.insert(mesh.attributes.begin(), x);
    EXPECT_EQ(not_written(mesh, MeshFormat::ply),
              NotKept{"PLY property names must be unique (a second x renamed; it reads back under "
                      "its new name)"});
    const Mesh back = read_back(mesh, MeshFormat::ply);
    EXPECT_EQ(back.attributes.at(0).name, "x_2");
}

TEST(AttributeRead, OffColoursAreBytesWhenIntegerAndFloatsOtherwise) {
    const Result<Mesh> bytes = parse_mesh(
        "COFF\n3 1\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 128\n3 0 1 2 9 8 7\n",
        MeshFormat::off, "a.off");
    ASSERT_TRUE(bytes.ok()) << bytes.error().message;
    ASSERT_EQ(bytes->attributes.size(), 2u);
    EXPECT_EQ(bytes->attributes[0].type, ScalarType::u8);
    EXPECT_EQ(bytes->attributes[0].components, 4u);
    EXPECT_EQ(bytes->attributes[1].scope, AttributeScope::face);
    EXPECT_EQ(bytes->attributes[1].values, (std::vector<double>{9, 8, 7}));
    const Result<Mesh> floats =
        parse_mesh("NCOFF\n3 0\n0 0 0 0 0 1 1 0.5 0\n1 0 0 0 0 1 0 1 0\n0 1 0 0 0 1 0 0 1\n",
                   MeshFormat::off, "a.off");
    EXPECT_FALSE(floats.ok());  // the keyword order is C before N: "CNOFF"
    const Result<Mesh> cn =
        parse_mesh("CNOFF\n3 0\n0 0 0 0 0 1 1 0.5 0\n1 0 0 0 0 1 0 1 0\n0 1 0 0 0 1 0 0 1\n",
                   MeshFormat::off, "a.off");
    ASSERT_TRUE(cn.ok()) << cn.error().message;
    ASSERT_EQ(cn->attributes.size(), 2u);
    EXPECT_EQ(cn->attributes[0].meaning, AttributeMeaning::normal);  // normals come first
    EXPECT_EQ(cn->attributes[1].type, ScalarType::f32);
    EXPECT_EQ(cn->attributes[1].values[1], 0.5);
}

TEST(AttributeRead, PlyLabelCommentsTurnAnIntPropertyIntoLabels) {
    const std::string text =
        "ply\nformat ascii 1.0\ncomment pmc-label usemtl red paint\ncomment pmc-label usemtl "
        "blue\ncomment made by hand\ncomment pmc-metadata mtllib a.mtl\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\nelement face 2\n"
        "property list uchar int vertex_indices\nproperty int usemtl\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1\n3 0 2 1 -1\n";
    const Result<Mesh> mesh = parse_mesh(text, MeshFormat::ply, "a.ply");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->attributes.size(), 1u);
    EXPECT_EQ(mesh->attributes[0].meaning, AttributeMeaning::label);
    EXPECT_EQ(mesh->attributes[0].labels, (std::vector<std::string>{"red paint", "blue"}));
    EXPECT_EQ(mesh->attributes[0].values, (std::vector<double>{1, -1}));
    EXPECT_EQ(mesh->metadata,
              (std::vector<MetadataLine>{{"comment", "made by hand"}, {"mtllib", "a.mtl"}}));
    std::string bad = text;
    bad.replace(bad.find("3 0 2 1 -1"), 10, "3 0 2 1 2");
    EXPECT_TRUE(fails_with(parse_mesh(bad, MeshFormat::ply, "a.ply"), ErrorCode::invalid_mesh,
                           {"a.ply", "face 1", "usemtl value 2 names no label (2 labels)"}));
}

TEST(AttributeRead, PlyGroupsOfMixedTypesStaySeparateScalars) {
    const std::string text =
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "property float z\nproperty uchar red\nproperty uchar green\nproperty float blue\n"
        "property float nx\nproperty float ny\nproperty float nz\nelement face 0\n"
        "property list uchar int vertex_indices\nend_header\n0 0 0 1 2 0.5 0 0 1\n";
    const Result<Mesh> mesh = parse_mesh(text, MeshFormat::ply, "a.ply");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    ASSERT_EQ(mesh->attributes.size(), 4u);
    EXPECT_EQ(mesh->attributes[0].name, "red");
    EXPECT_EQ(mesh->attributes[2].name, "blue");
    EXPECT_EQ(mesh->attributes[3].name, "normal");
    EXPECT_EQ(mesh->attributes[3].component_names, (std::vector<std::string>{"nx", "ny", "nz"}));
}

TEST(AttributeHostile, NonFiniteValuesAndBadReferencesAreErrorsNamingTheElement) {
    const std::string ply_head =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nproperty float red\nproperty float green\nproperty float blue\n"
        "element face 1\nproperty list uchar int vertex_indices\n"
        "property list uchar float texcoord\nend_header\n";
    EXPECT_TRUE(fails_with(parse_mesh(ply_head + "0 0 0 1 1 1\n1 0 0 nan 0 0\n0 1 0 0 0 0\n"
                                                 "3 0 1 2 0\n",
                                      MeshFormat::ply, "c.ply"),
                           ErrorCode::invalid_mesh, {"c.ply", "vertex 1", "red is NaN"}));
    EXPECT_TRUE(fails_with(parse_mesh(ply_head + "0 0 0 1 1 1\n1 0 0 0 0 0\n0 1 0 0 0 0\n"
                                                 "3 0 1 2 4 0 0 1 1\n",
                                      MeshFormat::ply, "c.ply"),
                           ErrorCode::invalid_mesh,
                           {"c.ply", "face 0", "texcoord has 4 values, expected 6"}));
    test::PlyBytes binary(false);
    binary.text(
        "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
        "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
        "property float nz\nend_header\n");
    binary.put(0.0f)
        .put(0.0f)
        .put(0.0f)
        .put(0.0f)
        .put(std::numeric_limits<float>::infinity())
        .put(0.0f);
    EXPECT_TRUE(fails_with(parse_mesh(binary.str(), MeshFormat::ply, "n.ply"),
                           ErrorCode::invalid_mesh, {"n.ply", "vertex 0", "ny is infinite"}));
    EXPECT_TRUE(fails_with(parse_mesh("COFF\n3 0\n0 0 0 1 1 1\n1 0 0 nan 1 1\n0 1 0 1 1 1\n",
                                      MeshFormat::off, "c.off"),
                           ErrorCode::invalid_mesh, {"c.off", "line 4", "vertex 1", "is NaN"}));
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\n";
    EXPECT_TRUE(fails_with(parse_mesh(obj + "vt nan 0\n", MeshFormat::obj, "t.obj"),
                           ErrorCode::invalid_mesh,
                           {"t.obj", "line 6", "texture coordinate 2", "u is NaN"}));
    EXPECT_TRUE(fails_with(parse_mesh("v 0 0 0 1 inf 0\n", MeshFormat::obj, "t.obj"),
                           ErrorCode::invalid_mesh, {"t.obj", "vertex 0", "colour g is infinite"}));
    EXPECT_TRUE(fails_with(
        parse_mesh(obj + "f 1/1 2/2 3/5\n", MeshFormat::obj, "t.obj"), ErrorCode::invalid_mesh,
        {"t.obj", "line 6", "face 0", "texture index 5 is out of range (2 vt lines in the file)"}));
    EXPECT_TRUE(fails_with(parse_mesh(obj + "f 1/0 2/1 3/1\n", MeshFormat::obj, "t.obj"),
                           ErrorCode::invalid_mesh,
                           {"t.obj", "face 0", "texture index 0 is invalid"}));
    EXPECT_TRUE(fails_with(parse_mesh(obj + "f 1/-3 2/1 3/1\n", MeshFormat::obj, "t.obj"),
                           ErrorCode::invalid_mesh,
                           {"t.obj", "relative texture index -3 reaches before the first vt"}));
    EXPECT_TRUE(
        fails_with(parse_mesh(obj + "vn 0 0 1\nf 1//1 2//2 3//1\n", MeshFormat::obj, "t.obj"),
                   ErrorCode::invalid_mesh,
                   {"t.obj", "line 7", "normal index 2 is out of range (1 vn lines"}));
}

// --- the attribute corpus -------------------------------------------------------------------

struct Expected {
    const char* file;
    std::vector<std::string> attributes;  // "name meaning scope type components"
    std::size_t metadata;
};

std::string describe(const MeshAttribute& a) {
    static constexpr const char* k_meaning[] = {"colour", "normal", "texcoord", "label", "scalar"};
    static constexpr const char* k_scope[] = {"vertex", "face", "corner"};
    static constexpr const char* k_type[] = {"i8", "u8", "i16", "u16", "i32", "u32", "f32", "f64"};
    return a.name + " " + k_meaning[static_cast<int>(a.meaning)] + " " +
           k_scope[static_cast<int>(a.scope)] + " " + k_type[static_cast<int>(a.type)] + " " +
           std::to_string(a.components);
}

// What each file's MANIFEST.tsv line says it carries, as the readers name it.
const std::vector<Expected>& expected_corpus() {
    static const std::vector<Expected> expected = {
        {"BoxTextured.ply", {"normal normal vertex f32 3", "texcoord texcoord vertex f32 2"}, 1},
        {"bunny.ply", {"confidence scalar vertex f32 1", "intensity scalar vertex f32 1"}, 1},
        {"capsule.obj",
         {"vt texcoord corner f32 2", "vn normal corner f32 3", "usemtl label face i32 1"},
         1},
        {"chair_model.obj",
         {"vt texcoord corner f32 2", "usemtl label face i32 1", "o label face i32 1",
          "s label face i32 1"},
         1},
        {"cycloidal.ply", {"colour colour vertex u8 4", "colour colour face u8 4"}, 1},
        {"fixed_top.ply", {"colour colour face u8 4"}, 1},
        {"fuze.obj",
         {"vt texcoord corner f32 2", "vn normal corner f32 3", "usemtl label face i32 1"},
         1},
        {"fuze.ply",
         {"colour colour vertex u8 4", "texcoord texcoord corner f32 2", "colour colour face u8 4"},
         2},
        {"groups.obj", {"vn normal corner f32 3", "g label face i32 1", "o label face i32 1"}, 0},
        {"ico4uv.obj",
         {"vt texcoord corner f32 2", "vn normal corner f32 3", "usemtl label face i32 1",
          "o label face i32 1", "s label face i32 1"},
         1},
        {"joined_tetrahedra.obj", {"vn normal corner f32 3", "o label face i32 1"}, 0},
        {"metadata.ply", {"face_type scalar face i8 1"}, 0},
        {"octagonal_pocket.ply", {}, 1},
        {"textured_tetrahedron.obj",
         {"vt texcoord corner f32 2", "vn normal corner f32 3", "o label face i32 1",
          "s label face i32 1"},
         0},
    };
    return expected;
}

std::filesystem::path attribute_corpus() {
    const char* dir = std::getenv("PMC_CORPUS_ATTRIBUTES_DIR");
    if (dir == nullptr || !std::filesystem::exists(std::filesystem::path(dir) / "MANIFEST.tsv"))
        return {};
    return dir;
}

TEST(AttributeCorpus, EveryFileReadsWithTheAttributesItsManifestLists) {
    const std::filesystem::path dir = attribute_corpus();
    if (dir.empty())
        GTEST_SKIP() << "PMC_CORPUS_ATTRIBUTES_DIR is unset or has no MANIFEST.tsv";
    std::ifstream manifest(dir / "MANIFEST.tsv");
    std::string line;
    std::getline(manifest, line);  // the header
    std::set<std::string> listed;
    while (std::getline(manifest, line)) {
        const std::string file = line.substr(0, line.find('\t'));
        if (!file.ends_with(".mtl") && !file.empty())
            listed.insert(file);
    }
    std::set<std::string> covered;
    for (const Expected& entry : expected_corpus()) {
        SCOPED_TRACE(entry.file);
        covered.insert(entry.file);
        const Result<MeshContents> contents = read_mesh_contents(dir / entry.file);
        ASSERT_TRUE(contents.ok()) << contents.error().message;
        std::vector<std::string> found;
        for (const MeshAttribute& a : contents->mesh.attributes)
            found.push_back(describe(a));
        EXPECT_EQ(found, entry.attributes);
        EXPECT_EQ(contents->mesh.metadata.size(), entry.metadata);
        EXPECT_EQ(contents->not_kept, NotKept{});
        // Through PLY every attribute comes back; through its own format too.
        const Mesh& mesh = contents->mesh;
        EXPECT_EQ(not_written(mesh, MeshFormat::ply), NotKept{});
        const MeshFormat own = *format_from_path(entry.file);
        const AttributeNames names =
            own == MeshFormat::ply ? AttributeNames::compare : AttributeNames::ignore;
        EXPECT_TRUE(same_mesh_bits(
            mesh, read_back(mesh, MeshFormat::ply, PlyEncoding::binary_little_endian), names));
        if (not_written(mesh, own).empty())
            EXPECT_TRUE(same_mesh_bits(mesh, read_back(mesh, own)));
    }
    EXPECT_EQ(covered, listed);
}

}  // namespace
}  // namespace pmc::io

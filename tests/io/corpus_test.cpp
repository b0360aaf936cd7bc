// The shared corpus of real meshes (PMC_CORPUS_DIR, see ../shared/corpus/README.md): every file
// in MANIFEST.tsv must read and validate exactly when the manifest says it is manifold, with
// the manifest's vertex and face counts; for manifold files the validator's statistics must
// agree with the manifest's independently computed ones. Skipped when the corpus is absent.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/mesh_file.hpp"

namespace pmc::io {
namespace {

namespace fs = std::filesystem;

struct ManifestEntry {
    std::string file;
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    bool manifold = false;
    std::map<std::string, std::uint64_t> stats;  // the "[key=value; ...]" part of the notes
};

std::vector<std::string> split(const std::string& line, char separator) {
    std::vector<std::string> parts;
    std::stringstream stream(line);
    std::string part;
    while (std::getline(stream, part, separator))
        parts.push_back(part);
    return parts;
}

std::map<std::string, std::uint64_t> parse_stats(const std::string& notes) {
    std::map<std::string, std::uint64_t> stats;
    const auto open = notes.rfind('[');
    const auto close = notes.rfind(']');
    if (open == std::string::npos || close == std::string::npos || close < open)
        return stats;
    for (std::string item : split(notes.substr(open + 1, close - open - 1), ';')) {
        while (!item.empty() && item.front() == ' ')
            item.erase(item.begin());
        const auto equals = item.find('=');
        if (equals == std::string::npos)
            continue;
        stats[item.substr(0, equals)] = std::stoull(item.substr(equals + 1));
    }
    return stats;
}

std::vector<ManifestEntry> read_manifest(const fs::path& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split(line, '\t');
    std::map<std::string, std::size_t> column;
    for (std::size_t i = 0; i < header.size(); ++i)
        column[header[i]] = i;
    for (const char* needed : {"file", "vertices", "faces", "manifold", "notes"}) {
        if (!column.contains(needed))
            ADD_FAILURE() << "MANIFEST.tsv has no column " << needed;
    }
    std::vector<ManifestEntry> entries;
    while (std::getline(in, line)) {
        if (line.empty())
            continue;
        const std::vector<std::string> fields = split(line, '\t');
        if (fields.size() < header.size()) {
            ADD_FAILURE() << "short manifest line: " << line;
            continue;
        }
        ManifestEntry entry;
        entry.file = fields[column["file"]];
        entry.vertices = std::stoull(fields[column["vertices"]]);
        entry.faces = std::stoull(fields[column["faces"]]);
        entry.manifold = fields[column["manifold"]] == "yes";
        entry.stats = parse_stats(fields[column["notes"]]);
        entries.push_back(std::move(entry));
    }
    return entries;
}

fs::path corpus_dir() {
    const char* dir = std::getenv("PMC_CORPUS_DIR");
    if (dir == nullptr || !fs::is_directory(dir) || !fs::exists(fs::path(dir) / "MANIFEST.tsv")) {
        return {};
    }
    return dir;
}

#define PMC_REQUIRE_CORPUS(dir)                                                           \
    const fs::path dir = corpus_dir();                                                    \
    if (dir.empty()) {                                                                    \
        GTEST_SKIP() << "PMC_CORPUS_DIR is unset or has no MANIFEST.tsv; corpus skipped"; \
    }

void check_statistics(const ManifestEntry& entry, const ManifoldReport& report) {
    const std::pair<const char*, std::uint64_t> expected[] = {
        {"boundary_edges", report.boundary_edges},
        {"boundary_loops", report.boundary_loops},
        {"components", report.components},
        {"unreferenced_vertices", report.unused_vertices},
    };
    for (const auto& [key, value] : expected) {
        const auto it = entry.stats.find(key);
        if (it == entry.stats.end())
            continue;
        EXPECT_EQ(value, it->second) << entry.file << ": " << key;
    }
}

TEST(Corpus, ReadAndValidateVerdictsMatchTheManifest) {
    PMC_REQUIRE_CORPUS(dir);
    const std::vector<ManifestEntry> entries = read_manifest(dir / "MANIFEST.tsv");
    ASSERT_FALSE(entries.empty());
    for (const ManifestEntry& entry : entries) {
        SCOPED_TRACE(entry.file);
        const Result<Mesh> mesh = read_mesh_file(dir / entry.file);
        ManifoldReport report;
        const Status valid = mesh.ok() ? validate_mesh(*mesh, entry.file, &report) : Status();
        const bool accepted = mesh.ok() && valid.ok();
        const std::string why = !mesh.ok()    ? mesh.error().message
                                : !valid.ok() ? valid.error().message
                                              : "read and validated";
        EXPECT_EQ(accepted, entry.manifold) << why;
        if (mesh.ok()) {
            EXPECT_EQ(mesh->vertex_count(), entry.vertices);
            EXPECT_EQ(mesh->face_count(), entry.faces);
        }
        if (accepted)
            check_statistics(entry, report);
        std::cout << "[ corpus   ] " << entry.file << ": "
                  << (accepted ? "accepted" : "refused: " + why) << "\n";
    }
}

TEST(Corpus, IgeaTriangleStripsUnpackToAClosedManifold) {
    PMC_REQUIRE_CORPUS(dir);
    const Result<Mesh> mesh = read_mesh_file(dir / "igea.ply");
    ASSERT_TRUE(mesh.ok()) << mesh.error().message;
    EXPECT_EQ(mesh->vertex_count(), 134345u);
    EXPECT_EQ(mesh->face_count(), 268686u);
    ManifoldReport report;
    const Status valid = validate_mesh(*mesh, "igea.ply", &report);
    ASSERT_TRUE(valid.ok()) << valid.error().message;
    EXPECT_EQ(report.boundary_edges, 0u);
    EXPECT_EQ(report.components, 1u);
}

// Each file goes through one writer, the writers taken in turn (OFF, OBJ, PLY in its three
// encodings), so real data exercises every writer without the suite paying for all of them
// on every file.
TEST(Corpus, FilesRoundTripBitForBitThroughTheWriters) {
    PMC_REQUIRE_CORPUS(dir);
    const std::pair<MeshFormat, PlyEncoding> writers[] = {
        {MeshFormat::off, PlyEncoding::ascii},
        {MeshFormat::obj, PlyEncoding::ascii},
        {MeshFormat::ply, PlyEncoding::ascii},
        {MeshFormat::ply, PlyEncoding::binary_little_endian},
        {MeshFormat::ply, PlyEncoding::binary_big_endian},
    };
    std::size_t turn = 0;
    for (const ManifestEntry& entry : read_manifest(dir / "MANIFEST.tsv")) {
        const Result<Mesh> mesh = read_mesh_file(dir / entry.file);
        if (!mesh.ok())
            continue;
        const auto [format, encoding] = writers[turn++ % std::size(writers)];
        WriteOptions options;
        options.ply_encoding = encoding;
        const Result<Mesh> back =
            parse_mesh(format_mesh(*mesh, format, options), format, entry.file);
        ASSERT_TRUE(back.ok()) << back.error().message;
        // All of it when the writer says it holds all of it (names only within one format),
        // else the geometry.
        const bool same_format = format_from_path(entry.file).value() == format;
        const test::AttributeNames names =
            same_format ? test::AttributeNames::compare : test::AttributeNames::ignore;
        EXPECT_TRUE(not_written(*mesh, format).empty()
                        ? test::same_mesh_bits(*mesh, *back, names)
                        : test::same_mesh_bits(test::geometry_of(*mesh), test::geometry_of(*back)))
            << entry.file << " as " << format_name(format);
    }
}

}  // namespace
}  // namespace pmc::io

// Format stability (format.hpp): tests/codec/golden/stable/vN holds streams written by the build
// that made format version N stable, and decoded.tsv there what every LOD of each decodes to
// (its counts and a hash of the whole decoded mesh, attributes included). Every later build
// must decode them to exactly that, and every version from the first stable one to the current
// one must have its directory. Those files are written once, when a version is made stable:
//   PMC_RECORD_STABLE=1 pmc_codec_tests --gtest_filter='StableFormat*'
// records the current golden streams (tests/codec/golden/*.pmc) for the current version when
// its directory does not exist yet, and never touches an existing one.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "format.hpp"
#include "pmc/codec/codec.hpp"

namespace pmc::codec {
namespace {

namespace fs = std::filesystem;

const fs::path k_golden_dir = fs::path(PMC_SOURCE_DIR) / "tests/codec/golden";

// FNV-1a, 64 bits, over everything a decoded mesh holds.
class MeshHash {
  public:
    void bytes(const void* data, std::size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) {
            m_state ^= p[i];
            m_state *= 0x100000001b3ull;
        }
    }
    void number(std::uint64_t v) { bytes(&v, sizeof v); }
    void real(double v) {
        std::uint64_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        number(bits);
    }
    void text(const std::string& t) {
        number(t.size());
        bytes(t.data(), t.size());
    }
    template <typename T>
    void list(const std::vector<T>& values) {
        number(values.size());
        for (const T& v : values)
            number(v);
    }
    std::uint64_t value() const { return m_state; }

  private:
    std::uint64_t m_state = 0xcbf29ce484222325ull;
};

std::uint64_t hash_mesh(const Mesh& mesh) {
    MeshHash h;
    h.number(mesh.positions.size());
    for (const Vec3d& p : mesh.positions) {
        for (const double c : p)
            h.real(c);
    }
    h.list(mesh.face_offsets);
    h.list(mesh.face_indices);
    h.list(mesh.line_offsets);
    h.list(mesh.line_indices);
    h.list(mesh.point_indices);
    h.number(mesh.attributes.size());
    for (const MeshAttribute& a : mesh.attributes) {
        h.text(a.name);
        h.number(static_cast<std::uint64_t>(a.scope));
        h.number(static_cast<std::uint64_t>(a.meaning));
        h.number(static_cast<std::uint64_t>(a.type));
        h.number(a.components);
        for (const std::string& n : a.component_names)
            h.text(n);
        h.number(a.values.size());
        for (const double v : a.values)
            h.real(v);
        h.list(a.corners);
        for (const std::string& l : a.labels)
            h.text(l);
    }
    h.number(mesh.metadata.size());
    for (const MetadataLine& m : mesh.metadata) {
        h.text(m.keyword);
        h.text(m.text);
    }
    return h.value();
}

std::vector<std::uint8_t> read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path version_dir(std::uint32_t version) {
    std::string name = "v";
    name += std::to_string(version);
    return k_golden_dir / "stable" / name;
}

// One line per LOD: file, LOD, prefix bytes, vertices, faces, hash of the decoded mesh.
std::string describe_lods(const std::string& file, const std::vector<std::uint8_t>& stream) {
    std::ostringstream out;
    const Result<StreamInfo> info = inspect(stream);
    EXPECT_TRUE(info.ok()) << file;
    if (!info.ok())
        return {};
    for (std::size_t k = 0; k < info->lods.size(); ++k) {
        const std::uint64_t end = info->lods[k].byte_end;
        const Result<Decoded> decoded = decode(std::span(stream).first(end));
        EXPECT_TRUE(decoded.ok()) << file << " LOD " << k;
        if (!decoded.ok())
            return {};
        out << file << '\t' << k << '\t' << end << '\t' << decoded->mesh.vertex_count() << '\t'
            << decoded->mesh.face_count() << '\t' << std::hex << hash_mesh(decoded->mesh)
            << std::dec << '\n';
    }
    return out.str();
}

void record_current_version() {
    const fs::path dir = version_dir(k_format_version);
    if (fs::exists(dir))
        return;  // recorded when the version was made stable: never rewritten
    fs::create_directories(dir);
    std::string manifest;
    for (const auto& entry : fs::directory_iterator(k_golden_dir)) {
        if (entry.path().extension() != ".pmc")
            continue;
        const std::string file = entry.path().filename().string();
        fs::copy_file(entry.path(), dir / file);
        manifest += describe_lods(file, read_file(entry.path()));
    }
    std::ofstream(dir / "decoded.tsv") << manifest;
}

TEST(StableFormat, EveryStableVersionDecodesAsItDidWhenItWasMadeStable) {
    if (std::getenv("PMC_RECORD_STABLE") != nullptr)
        record_current_version();
    std::size_t lods = 0;
    for (std::uint32_t version = k_first_stable_version; version <= k_format_version; ++version) {
        SCOPED_TRACE("version " + std::to_string(version));
        const fs::path dir = version_dir(version);
        std::ifstream manifest(dir / "decoded.tsv");
        ASSERT_TRUE(manifest) << dir << " is missing: every version from the first stable one "
                              << "on is stable (format.hpp); record it with PMC_RECORD_STABLE=1";
        // Lines grouped by file, in LOD order, as describe_lods() writes them.
        std::string expected_all, line;
        std::vector<std::string> files;
        while (std::getline(manifest, line)) {
            expected_all += line + '\n';
            const std::string file = line.substr(0, line.find('\t'));
            if (files.empty() || files.back() != file)
                files.push_back(file);
            ++lods;
        }
        ASSERT_FALSE(files.empty());
        std::string decoded_all;
        for (const std::string& file : files) {
            const std::vector<std::uint8_t> stream = read_file(dir / file);
            ASSERT_FALSE(stream.empty()) << file;
            EXPECT_TRUE(is_decodable_format(stream)) << file;
            decoded_all += describe_lods(file, stream);
        }
        EXPECT_EQ(decoded_all, expected_all);
    }
    EXPECT_GT(lods, 0u);
}

// The hash sees every part of a mesh, so a decoder that changed any of them would be caught.
TEST(StableFormat, TheMeshHashSeesEveryPartOfAMesh) {
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.add_face({0, 1, 2});
    MeshAttribute label;
    label.name = "g";
    label.meaning = AttributeMeaning::label;
    label.scope = AttributeScope::face;
    label.type = ScalarType::i32;
    label.labels = {"a"};
    label.values = {0};
    mesh.attributes = {label};
    mesh.metadata = {{"comment", "x"}};
    const std::uint64_t base = hash_mesh(mesh);
    std::vector<Mesh> changed(6, mesh);
    changed[0].positions[1][0] = std::nextafter(1.0, 2.0);
    changed[1].face_indices = {0, 2, 1};
    changed[2].point_indices = {1};
    changed[3].attributes[0].labels[0] = "b";
    changed[4].metadata[0].text = "y";
    changed[5].add_line(std::vector<std::uint32_t>{0, 1});
    for (std::size_t i = 0; i < changed.size(); ++i)
        EXPECT_NE(hash_mesh(changed[i]), base) << i;
}

}  // namespace
}  // namespace pmc::codec

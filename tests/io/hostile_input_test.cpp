// Readers on hostile bytes: every prefix of a valid file and thousands of deterministic random
// mutations must end in a clean error or a mesh that obeys the element rules (indices in
// range, degree >= 3, no repeats, finite coordinates), never a crash, a hang or a sanitizer
// report. Each input gets its own exact-size allocation so overreads are caught.

#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_util.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/mesh_file.hpp"

namespace pmc::io {
namespace {

struct Sample {
    const char* name;
    MeshFormat format;
    std::string bytes;
};

std::vector<Sample> samples() {
    const Mesh mesh = test::awkward_mesh();
    WriteOptions ascii;
    ascii.ply_encoding = PlyEncoding::ascii;
    WriteOptions big;
    big.ply_encoding = PlyEncoding::binary_big_endian;
    return {
        {"m.off", MeshFormat::off, format_mesh(mesh, MeshFormat::off)},
        {"m.obj", MeshFormat::obj, format_mesh(mesh, MeshFormat::obj)},
        {"m.ply", MeshFormat::ply, format_mesh(mesh, MeshFormat::ply, ascii)},
        {"m.ply", MeshFormat::ply, format_mesh(mesh, MeshFormat::ply)},
        {"m.ply", MeshFormat::ply, format_mesh(mesh, MeshFormat::ply, big)},
        {"m.obj", MeshFormat::obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 -1/1\n"},
    };
}

// Parses a private copy of exactly `bytes.size()` bytes; checks what the reader promises.
void check_parse(const Sample& sample, std::string_view bytes) {
    const std::unique_ptr<char[]> copy(new char[bytes.size() + (bytes.empty() ? 1 : 0)]);
    std::memcpy(copy.get(), bytes.data(), bytes.size());
    const Result<Mesh> mesh =
        parse_mesh(std::string_view(copy.get(), bytes.size()), sample.format, sample.name);
    if (!mesh.ok()) {
        EXPECT_NE(mesh.error().message.find(sample.name), std::string::npos)
            << mesh.error().message;
        return;
    }
    // An accepted mesh passes every element rule; only manifoldness may still fail.
    const Status valid = validate_mesh(*mesh);
    if (!valid.ok()) {
        EXPECT_EQ(valid.error().code, ErrorCode::non_manifold) << valid.error().message;
    }
}

TEST(HostileInput, EveryPrefixFailsCleanlyOrParses) {
    for (const Sample& sample : samples()) {
        for (std::size_t size = 0; size <= sample.bytes.size(); ++size) {
            check_parse(sample, std::string_view(sample.bytes).substr(0, size));
        }
    }
}

TEST(HostileInput, RandomMutationsFailCleanlyOrParse) {
    std::mt19937 random(20240611);  // fixed: the same inputs on every run
    const char k_interesting[] = {'\0', '\n', '\r', ' ', '-', '+', '.',    '/',
                                  '#',  'e',  'n',  '9', '0', '1', '\xff', '\x7f'};
    for (const Sample& sample : samples()) {
        for (int round = 0; round < 1500; ++round) {
            std::string bytes = sample.bytes;
            const int edits = 1 + static_cast<int>(random() % 4);
            for (int e = 0; e < edits && !bytes.empty(); ++e) {
                const std::size_t at = random() % bytes.size();
                switch (random() % 4) {
                    case 0:
                        bytes[at] = static_cast<char>(random() % 256);
                        break;
                    case 1:
                        bytes[at] = k_interesting[random() % sizeof k_interesting];
                        break;
                    case 2:
                        bytes.erase(at, 1 + random() % 8);
                        break;
                    default:
                        bytes.insert(at, 1, k_interesting[random() % sizeof k_interesting]);
                }
            }
            check_parse(sample, bytes);
        }
    }
}

}  // namespace
}  // namespace pmc::io

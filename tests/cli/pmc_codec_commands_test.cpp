// End-to-end tests of `pmc encode`, `decode`, `info` and `sample`: they run the real binary on
// the sample meshes in a temporary directory.

#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "json_reader.hpp"
#include "mesh_compare.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/synthetic.hpp"
#include "temp_dir.hpp"

namespace pmc::test {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
    int exit_code = -1;
    std::string out;
    std::string err;
};

std::string shell_quote(const std::string& text) {
    std::string quoted = "'";
    for (char c : text)
        quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

class PmcCommand : public TempDirTest {
  protected:
    // Runs `pmc args...`, capturing its output in files of the temporary directory.
    CommandRun pmc(const std::vector<std::string>& args) {
        std::string command = shell_quote(PMC_BINARY_DIR "/cli/pmc");
        for (const std::string& arg : args)
            command += " " + shell_quote(arg);
        command += " >" + shell_quote(temp_dir().file("stdout.txt").string()) + " 2>" +
                   shell_quote(temp_dir().file("stderr.txt").string());
        const int status = std::system(command.c_str());
        CommandRun run;
        run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        run.out = temp_dir().read_file("stdout.txt");
        run.err = temp_dir().read_file("stderr.txt");
        return run;
    }

    std::string path(const std::string& name) { return temp_dir().file(name).string(); }

    // `pmc sample` into samples/, then the path of the sample named `name`, whatever its format.
    fs::path sample_file(const std::string& name) {
        const CommandRun run = pmc({"sample", path("samples")});
        EXPECT_EQ(run.exit_code, 0) << run.err;
        for (const auto& entry : fs::directory_iterator(temp_dir().file("samples"))) {
            if (entry.path().stem() == name)
                return entry.path();
        }
        ADD_FAILURE() << "pmc sample wrote no file for " << name;
        return {};
    }

    // Encodes `input` to `output` (default options) and returns `pmc info --json` parsed.
    JsonValue encode_and_inspect(const fs::path& input, const std::string& output) {
        const CommandRun encoded = pmc({"encode", input.string(), "-o", output});
        EXPECT_EQ(encoded.exit_code, 0) << encoded.err;
        const CommandRun info = pmc({"info", output, "--json"});
        EXPECT_EQ(info.exit_code, 0) << info.err;
        JsonParse parsed = parse_json(info.out);
        EXPECT_TRUE(parsed.value) << parsed.error << " in:\n" << info.out;
        return parsed.value ? std::move(*parsed.value) : JsonValue{};
    }
};

// A number as text that reads back as the same double (std::to_string keeps 6 decimals).
std::string exact_text(double value) {
    std::ostringstream out;
    out << std::setprecision(17) << value;
    return out.str();
}

std::vector<std::string> sample_names() {
    std::vector<std::string> names;
    for (const auto& sample : io::synthetic::sample_meshes())
        names.push_back(sample.name);
    return names;
}

TEST_F(PmcCommand, SampleWritesEveryMeshInMixedFormats) {
    const CommandRun run = pmc({"sample", path("new/samples")});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto samples = io::synthetic::sample_meshes();
    std::set<std::string> formats;
    for (const auto& sample : samples) {
        SCOPED_TRACE(sample.name);
        fs::path file;
        for (const auto& entry : fs::directory_iterator(temp_dir().file("new/samples"))) {
            if (entry.path().stem() == sample.name)
                file = entry.path();
        }
        ASSERT_FALSE(file.empty());
        formats.insert(file.extension().string());
        const auto mesh = io::read_mesh_file(file);
        ASSERT_TRUE(mesh.ok()) << mesh.error().message;
        EXPECT_EQ(mesh->positions, sample.mesh.positions);
        EXPECT_EQ(mesh->face_indices, sample.mesh.face_indices);
        EXPECT_EQ(mesh->face_offsets, sample.mesh.face_offsets);
        EXPECT_NE(run.out.find(file.string()), std::string::npos) << run.out;
    }
    EXPECT_EQ(formats, (std::set<std::string>{".off", ".obj", ".ply"}));
}

class PmcRoundTrip : public PmcCommand, public ::testing::WithParamInterface<std::string> {};

// encode -> info --json -> decode every LOD, by index and by byte budget.
TEST_P(PmcRoundTrip, EveryLodDecodesToTheTablesCounts) {
    const fs::path input = sample_file(GetParam());
    ASSERT_FALSE(input.empty());
    const auto original = io::read_mesh_file(input);
    ASSERT_TRUE(original.ok()) << original.error().message;
    const std::string stream = path("mesh.pmc");
    const JsonValue info = encode_and_inspect(input, stream);
    ASSERT_FALSE(info.is_null());

    EXPECT_EQ(info["bits"].as_uint(), 12u);
    EXPECT_EQ(info["vertices"].as_uint(), original->vertex_count());
    EXPECT_EQ(info["faces"].as_uint(), original->face_count());
    ASSERT_TRUE(info.has("format_version"));
    ASSERT_TRUE(info["options"].has("lifting"));
    const auto& lods = info["lods"].as_array();
    ASSERT_FALSE(lods.empty());
    EXPECT_EQ(lods.back()["bytes"].as_uint(), fs::file_size(stream));
    EXPECT_EQ(lods.back()["vertices"].as_uint(), original->vertex_count());
    EXPECT_EQ(lods.back()["faces"].as_uint(), original->face_count());

    for (std::size_t k = 0; k < lods.size(); ++k) {
        SCOPED_TRACE("LOD " + std::to_string(k));
        const JsonValue& lod = lods[k];
        EXPECT_EQ(lod["index"].as_uint(), k);
        const std::string bytes = std::to_string(lod["bytes"].as_uint());
        for (const std::vector<std::string>& how :
             {std::vector<std::string>{"--lod", std::to_string(k)},
              std::vector<std::string>{"--max-bytes", bytes}}) {
            const std::string output = path("lod" + std::to_string(k) + ".off");
            std::vector<std::string> args = {"decode", stream, "-o", output};
            args.insert(args.end(), how.begin(), how.end());
            const CommandRun run = pmc(args);
            ASSERT_EQ(run.exit_code, 0) << how[0] << ": " << run.err;
            EXPECT_NE(run.err.find("LOD " + std::to_string(k)), std::string::npos) << run.err;
            const auto decoded = io::read_mesh_file(output);
            ASSERT_TRUE(decoded.ok()) << decoded.error().message;
            EXPECT_TRUE(is_valid_manifold(*decoded));
            EXPECT_EQ(decoded->vertex_count(), lod["vertices"].as_uint()) << how[0];
            EXPECT_EQ(decoded->face_count(), lod["faces"].as_uint()) << how[0];
            if (k + 1 == lods.size()) {
                EXPECT_TRUE(same_mesh_by_position(*original, *decoded, info["step"].as_double()));
            }
            fs::remove(output);
        }
    }
}

// A budget one byte short of a LOD's end decodes the LOD before it.
TEST_P(PmcRoundTrip, OneByteShortOfALodDecodesTheOneBefore) {
    const fs::path input = sample_file(GetParam());
    ASSERT_FALSE(input.empty());
    const std::string stream = path("mesh.pmc");
    const JsonValue info = encode_and_inspect(input, stream);
    ASSERT_FALSE(info.is_null());
    const auto& lods = info["lods"].as_array();
    for (std::size_t k = 1; k < lods.size(); ++k) {
        SCOPED_TRACE("LOD " + std::to_string(k));
        const std::string output = path("before.ply");
        const CommandRun run = pmc({"decode", stream, "-o", output, "--max-bytes",
                                    std::to_string(lods[k]["bytes"].as_uint() - 1)});
        ASSERT_EQ(run.exit_code, 0) << run.err;
        EXPECT_NE(run.err.find("LOD " + std::to_string(k - 1)), std::string::npos) << run.err;
        const auto decoded = io::read_mesh_file(output);
        ASSERT_TRUE(decoded.ok()) << decoded.error().message;
        EXPECT_EQ(decoded->vertex_count(), lods[k - 1]["vertices"].as_uint());
        EXPECT_EQ(decoded->face_count(), lods[k - 1]["faces"].as_uint());
    }
}

INSTANTIATE_TEST_SUITE_P(Samples, PmcRoundTrip, ::testing::ValuesIn(sample_names()),
                         [](const auto& test) { return test.param; });

TEST_F(PmcCommand, EncodeOptionsAreRecordedInTheStream) {
    const fs::path input = sample_file("mixed_degrees");
    ASSERT_FALSE(input.empty());
    const std::string stream = path("options.pmc");
    const CommandRun run = pmc({"encode", input.string(), "-o", stream, "--bits", "10",
                                "--no-lifting", "--no-curvature-prediction",
                                "--no-connectivity-prediction", "--adaptive-quantization"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const CommandRun info = pmc({"info", stream, "--json"});
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const JsonParse parsed = parse_json(info.out);
    ASSERT_TRUE(parsed.value) << parsed.error;
    const JsonValue& json = *parsed.value;
    EXPECT_EQ(json["bits"].as_uint(), 10u);
    EXPECT_FALSE(json["options"]["lifting"].as_bool());
    EXPECT_FALSE(json["options"]["curvature_prediction"].as_bool());
    EXPECT_FALSE(json["options"]["connectivity_prediction"].as_bool());
    EXPECT_TRUE(json["options"]["adaptive_quantization"].as_bool());
}

TEST_F(PmcCommand, InfoTextShowsTheLodTable) {
    const fs::path input = sample_file("torus");
    ASSERT_FALSE(input.empty());
    const std::string stream = path("torus.pmc");
    ASSERT_EQ(pmc({"encode", input.string(), "-o", stream}).exit_code, 0);
    const CommandRun info = pmc({"info", stream});
    ASSERT_EQ(info.exit_code, 0) << info.err;
    EXPECT_NE(info.out.find("byte end"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("12 bits"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("(complete)"), std::string::npos) << info.out;
}

TEST_F(PmcCommand, ATruncatedFileDecodesToACoarserLod) {
    const fs::path input = sample_file("bumpy_sphere");
    ASSERT_FALSE(input.empty());
    const std::string stream = path("sphere.pmc");
    const JsonValue info = encode_and_inspect(input, stream);
    ASSERT_FALSE(info.is_null());
    const auto& lods = info["lods"].as_array();
    ASSERT_GE(lods.size(), 2u);
    const std::string bytes = temp_dir().read_file("sphere.pmc");
    temp_dir().write_file("cut.pmc", bytes.substr(0, lods[lods.size() - 1]["bytes"].as_uint() - 1));
    const CommandRun run = pmc({"decode", path("cut.pmc"), "-o", path("cut.obj")});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.err.find("LOD " + std::to_string(lods.size() - 2)), std::string::npos) << run.err;
    const CommandRun prefix_info = pmc({"info", path("cut.pmc")});
    EXPECT_EQ(prefix_info.exit_code, 0) << prefix_info.err;
    EXPECT_NE(prefix_info.out.find("(a prefix)"), std::string::npos) << prefix_info.out;
}

TEST_F(PmcCommand, InfoReportsEachLodsStoredDistortionUnlessItWasNotMeasured) {
    const fs::path input = sample_file("bumpy_sphere");
    ASSERT_FALSE(input.empty());
    const JsonValue measured = encode_and_inspect(input, path("measured.pmc"));
    ASSERT_FALSE(measured.is_null());
    EXPECT_TRUE(measured["options"]["distortion"].as_bool());
    for (const JsonValue& lod : measured["lods"].as_array()) {
        EXPECT_GE(lod["hausdorff"].as_double(), lod["rms"].as_double());
        EXPECT_GT(lod["rms"].as_double(), 0.0);
    }
    ASSERT_EQ(pmc({"encode", input.string(), "-o", path("plain.pmc"), "--no-distortion"}).exit_code,
              0);
    const CommandRun info = pmc({"info", path("plain.pmc"), "--json"});
    const JsonParse plain = parse_json(info.out);
    ASSERT_TRUE(plain.value) << plain.error;
    EXPECT_FALSE((*plain.value)["options"]["distortion"].as_bool());
    for (const JsonValue& lod : (*plain.value)["lods"].as_array()) {
        EXPECT_TRUE(lod["rms"].is_null());
        EXPECT_TRUE(lod["hausdorff"].is_null());
    }
    const CommandRun refused =
        pmc({"decode", path("plain.pmc"), "-o", path("x.off"), "--max-error", "0.01"});
    EXPECT_EQ(refused.exit_code, 1);
    EXPECT_NE(refused.err.find("stores no per-LOD errors"), std::string::npos) << refused.err;
}

// --threads: how many threads the encode may use; the stream does not depend on it.
TEST_F(PmcCommand, EncodeGivesTheSameStreamWhateverItsThreads) {
    const fs::path input = sample_file("bumpy_sphere");
    ASSERT_FALSE(input.empty());
    ASSERT_EQ(pmc({"encode", input.string(), "-o", path("all.pmc")}).exit_code, 0);
    for (const char* threads : {"1", "2", "3"}) {
        const std::string name = std::string("threads") + threads + ".pmc";
        const CommandRun run =
            pmc({"encode", input.string(), "-o", path(name), "--threads", threads});
        ASSERT_EQ(run.exit_code, 0) << run.err;
        EXPECT_EQ(temp_dir().read_file(name), temp_dir().read_file("all.pmc")) << threads;
    }
    const CommandRun refused =
        pmc({"encode", input.string(), "-o", path("bad.pmc"), "--threads", "-1"});
    EXPECT_NE(refused.exit_code, 0);
    EXPECT_NE(refused.err.find("--threads"), std::string::npos) << refused.err;
}

// --max-error: the coarsest LOD whose stored RMS (or maximum) is within the bound, and only
// its prefix is decoded; with --max-bytes, the finest LOD that fits, which must meet it.
TEST_F(PmcCommand, MaxErrorPicksTheCoarsestLodWithinIt) {
    const fs::path input = sample_file("bumpy_sphere");
    ASSERT_FALSE(input.empty());
    const std::string stream = path("sphere.pmc");
    const JsonValue info = encode_and_inspect(input, stream);
    ASSERT_FALSE(info.is_null());
    const auto& lods = info["lods"].as_array();
    ASSERT_GE(lods.size(), 3u);
    for (const char* measure : {"rms", "hausdorff"}) {
        for (std::size_t k = 0; k < lods.size(); ++k) {
            const double bound = lods[k][measure].as_double();
            std::size_t expected = 0;
            while (lods[expected][measure].as_double() > bound)
                ++expected;
            std::vector<std::string> args = {"decode",      stream,        "-o",
                                             path("e.off"), "--max-error", exact_text(bound)};
            if (std::string(measure) == "hausdorff")
                args.push_back("--hausdorff");
            const CommandRun run = pmc(args);
            ASSERT_EQ(run.exit_code, 0) << run.err;
            EXPECT_NE(run.err.find("decoded LOD " + std::to_string(expected) + " "),
                      std::string::npos)
                << measure << " bound of LOD " << k << ": " << run.err;
            EXPECT_NE(run.err.find("from " + std::to_string(lods[expected]["bytes"].as_uint()) +
                                   " bytes"),
                      std::string::npos)
                << run.err;
        }
    }
    // Below every LOD's error: no LOD, and the message says what the finest has.
    const CommandRun none = pmc({"decode", stream, "-o", path("n.off"), "--max-error", "1e-12"});
    EXPECT_EQ(none.exit_code, 1);
    EXPECT_NE(none.err.find("no LOD has"), std::string::npos) << none.err;
    EXPECT_FALSE(fs::exists(path("n.off")));
    // With a byte budget that holds only a coarse LOD, a tight bound fails and names the LOD
    // that meets it.
    const double tight = lods.back()["rms"].as_double() * 1.0001;
    const std::string one = std::to_string(lods[1]["bytes"].as_uint());
    const CommandRun both = pmc({"decode", stream, "-o", path("b.off"), "--max-error",
                                 exact_text(tight), "--max-bytes", one});
    EXPECT_EQ(both.exit_code, 1);
    EXPECT_NE(both.err.find("meets it and needs"), std::string::npos) << both.err;
    const CommandRun loose =
        pmc({"decode", stream, "-o", path("l.off"), "--max-error", "1", "--max-bytes", one});
    ASSERT_EQ(loose.exit_code, 0) << loose.err;
    EXPECT_NE(loose.err.find("decoded LOD 1 "), std::string::npos) << loose.err;
}

TEST_F(PmcCommand, TriangulateWritesTheLodAsTriangles) {
    const fs::path input = sample_file("mixed_degrees");
    ASSERT_FALSE(input.empty());
    const std::string stream = path("mixed.pmc");
    const JsonValue info = encode_and_inspect(input, stream);
    ASSERT_FALSE(info.is_null());
    const CommandRun polygons = pmc({"decode", stream, "-o", path("p.off"), "--lod", "1"});
    ASSERT_EQ(polygons.exit_code, 0) << polygons.err;
    const CommandRun triangles =
        pmc({"decode", stream, "-o", path("t.off"), "--lod", "1", "--triangulate"});
    ASSERT_EQ(triangles.exit_code, 0) << triangles.err;
    const auto p = io::read_mesh_file(path("p.off"));
    const auto t = io::read_mesh_file(path("t.off"));
    ASSERT_TRUE(p.ok() && t.ok());
    std::size_t expected = 0;
    for (std::size_t f = 0; f < p->face_count(); ++f) {
        EXPECT_GE(p->face_degree(f), 3u);
        expected += p->face_degree(f) - 2;
    }
    ASSERT_EQ(t->face_count(), expected);
    for (std::size_t f = 0; f < t->face_count(); ++f)
        EXPECT_EQ(t->face_degree(f), 3u);
    EXPECT_EQ(t->positions, p->positions);
}

// --- Failures: a message on stderr naming the file, a non-zero exit, no output -------------

// Two tetrahedra sharing an edge (four faces on it), a two-vertex face, a face with a vertex
// twice, a polyline and points: archived and restored through the files as written.
constexpr const char* k_odd_obj =
    "v 1 1 1\nv 1 -1 -1\nv -1 1 -1\nv -1 -1 1\nv 2 2 2\nv 2 -2 0\nv 0.125 3 3\n"
    "f 1 2 3\nf 2 1 4\nf 1 3 4\nf 3 2 4\n"
    "f 1 2 5\nf 2 1 6\nf 1 5 6\nf 5 2 6\n"
    "f 4 7\nf 3 7 3 6\nl 1 7 4\np 7 6\n";

TEST_F(PmcCommand, NonManifoldFileRoundTripsThroughTheFiles) {
    const fs::path input = temp_dir().write_file("odd.obj", k_odd_obj);
    const CommandRun encode = pmc({"encode", input.string(), "-o", path("odd.pmc")});
    ASSERT_EQ(encode.exit_code, 0) << encode.err;
    const CommandRun info = pmc({"info", path("odd.pmc"), "--json"});
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const JsonParse parsed = parse_json(info.out);
    ASSERT_TRUE(parsed.value) << parsed.error;
    const auto& lods = (*parsed.value)["lods"].as_array();
    ASSERT_GE(lods.size(), 2u);
    EXPECT_TRUE(lods.back()["restores_input"].as_bool());
    EXPECT_FALSE(lods.front()["restores_input"].as_bool());
    const CommandRun decode = pmc({"decode", path("odd.pmc"), "-o", path("back.obj")});
    ASSERT_EQ(decode.exit_code, 0) << decode.err;
    auto original = io::read_mesh_file(input);
    auto back = io::read_mesh_file(path("back.obj"));
    ASSERT_TRUE(original.ok() && back.ok());
    EXPECT_TRUE(test::same_mesh_by_position(*original, *back, (*parsed.value)["step"].as_double()));
}

TEST_F(PmcCommand, ExactPositionsComeBackAsTheFileWroteThem) {
    const fs::path input =
        temp_dir().write_file("exact.obj",
                              "v 0.1 0.2 0.3\nv 1.000001 -0.7 0.333\nv -2.5 1e-05 0.1234567\n"
                              "v 0.5 0.5 -1.75\nf 1 2 3\nf 2 1 4\nf 1 3 4\nf 3 2 4\n");
    const CommandRun encode =
        pmc({"encode", input.string(), "-o", path("exact.pmc"), "--exact-positions"});
    ASSERT_EQ(encode.exit_code, 0) << encode.err;
    const CommandRun info = pmc({"info", path("exact.pmc")});
    EXPECT_NE(info.out.find("exact positions yes"), std::string::npos) << info.out;
    ASSERT_EQ(pmc({"decode", path("exact.pmc"), "-o", path("exact-back.obj")}).exit_code, 0);
    auto original = io::read_mesh_file(input);
    auto back = io::read_mesh_file(path("exact-back.obj"));
    ASSERT_TRUE(original.ok() && back.ok());
    std::vector<Vec3d> want = original->positions, got = back->positions;
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);  // every double equal, not within a cell
    const CommandRun plain = pmc({"encode", input.string(), "-o", path("plain.pmc")});
    ASSERT_EQ(plain.exit_code, 0) << plain.err;
    ASSERT_EQ(pmc({"decode", path("plain.pmc"), "-o", path("plain-back.obj")}).exit_code, 0);
    auto quantized = io::read_mesh_file(path("plain-back.obj"));
    ASSERT_TRUE(quantized.ok());
    std::vector<Vec3d> near = quantized->positions;
    std::sort(near.begin(), near.end());
    EXPECT_NE(near, want) << "the grid alone would not give these numbers back";
}

TEST_F(PmcCommand, MissingInputFailsAndNamesIt) {
    const std::string missing = path("no-such-mesh.off");
    const CommandRun encode = pmc({"encode", missing, "-o", path("out.pmc")});
    EXPECT_EQ(encode.exit_code, 1);
    EXPECT_NE(encode.err.find(missing), std::string::npos) << encode.err;
    EXPECT_FALSE(fs::exists(path("out.pmc")));

    const std::string missing_stream = path("no-such-stream.pmc");
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"decode", missing_stream, "-o", path("out.off")},
          std::vector<std::string>{"info", missing_stream}}) {
        const CommandRun run = pmc(args);
        EXPECT_EQ(run.exit_code, 1) << args[0];
        EXPECT_NE(run.err.find(missing_stream), std::string::npos) << run.err;
    }
    EXPECT_FALSE(fs::exists(path("out.off")));
}

TEST_F(PmcCommand, InvalidMeshFailsAndNamesIt) {
    // A face names a vertex the file does not have.
    const fs::path input = temp_dir().write_file(
        "broken.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 0 1 4\n");
    const CommandRun run = pmc({"encode", input.string(), "-o", path("out.pmc")});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find(input.string()), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(path("out.pmc")));
}

TEST_F(PmcCommand, CorruptStreamFailsWithoutOutput) {
    const fs::path input = sample_file("torus");
    ASSERT_FALSE(input.empty());
    ASSERT_EQ(pmc({"encode", input.string(), "-o", path("good.pmc")}).exit_code, 0);
    std::string bytes = temp_dir().read_file("good.pmc");
    std::string bad_magic = bytes;
    bad_magic[0] = static_cast<char>(bad_magic[0] ^ 0x5a);
    temp_dir().write_file("bad-magic.pmc", bad_magic);
    temp_dir().write_file("garbage.pmc", std::string(4000, '\x7f'));
    temp_dir().write_file("empty.pmc", "");
    for (const std::string name : {"bad-magic.pmc", "garbage.pmc", "empty.pmc"}) {
        SCOPED_TRACE(name);
        const CommandRun decode = pmc({"decode", path(name), "-o", path("out.off")});
        EXPECT_EQ(decode.exit_code, 1);
        EXPECT_NE(decode.err.find(path(name)), std::string::npos) << decode.err;
        EXPECT_FALSE(fs::exists(path("out.off")));
        const CommandRun info = pmc({"info", path(name)});
        EXPECT_EQ(info.exit_code, 1);
        EXPECT_NE(info.err.find(path(name)), std::string::npos) << info.err;
    }
}

TEST_F(PmcCommand, BitsOutOfRangeIsAUsageError) {
    const fs::path input = sample_file("torus");
    ASSERT_FALSE(input.empty());
    for (const char* bits : {"3", "25", "twelve"}) {
        SCOPED_TRACE(bits);
        const CommandRun run =
            pmc({"encode", input.string(), "-o", path("out.pmc"), "--bits", bits});
        EXPECT_EQ(run.exit_code, 2);
        EXPECT_NE(run.err.find("--bits"), std::string::npos) << run.err;
        EXPECT_NE(run.err.find("Usage"), std::string::npos) << run.err;
        EXPECT_FALSE(fs::exists(path("out.pmc")));
    }
    for (const char* bits : {"4", "24"}) {
        SCOPED_TRACE(bits);
        const CommandRun run =
            pmc({"encode", input.string(), "-o", path("out.pmc"), "--bits", bits});
        EXPECT_EQ(run.exit_code, 0) << run.err;
    }
}

TEST_F(PmcCommand, FailedCommandKeepsAnExistingOutput) {
    temp_dir().write_file("out.pmc", "previous");
    temp_dir().write_file("out.off", "previous");
    EXPECT_EQ(pmc({"encode", path("missing.off"), "-o", path("out.pmc")}).exit_code, 1);
    temp_dir().write_file("garbage.pmc", "not a stream");
    EXPECT_EQ(pmc({"decode", path("garbage.pmc"), "-o", path("out.off")}).exit_code, 1);
    EXPECT_EQ(temp_dir().read_file("out.pmc"), "previous");
    EXPECT_EQ(temp_dir().read_file("out.off"), "previous");
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(temp_path()))
        ++files;
    EXPECT_EQ(files, 5u);  // out.pmc, out.off, garbage.pmc, stdout.txt, stderr.txt
}

TEST_F(PmcCommand, MaxBytesBelowTheBaseMeshNamesTheSizeNeeded) {
    const fs::path input = sample_file("grid_with_holes");
    ASSERT_FALSE(input.empty());
    const std::string stream = path("grid.pmc");
    const JsonValue info = encode_and_inspect(input, stream);
    ASSERT_FALSE(info.is_null());
    const std::uint64_t base_end = info["lods"][0]["bytes"].as_uint();
    const CommandRun run =
        pmc({"decode", stream, "-o", path("out.off"), "--max-bytes", std::to_string(base_end - 1)});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find(std::to_string(base_end)), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(stream), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(path("out.off")));
    const CommandRun tiny = pmc({"decode", stream, "-o", path("out.off"), "--max-bytes", "1"});
    EXPECT_EQ(tiny.exit_code, 1);
    EXPECT_NE(tiny.err.find(stream), std::string::npos) << tiny.err;
    EXPECT_FALSE(fs::exists(path("out.off")));
}

TEST_F(PmcCommand, LodPastTheLastFails) {
    const fs::path input = sample_file("torus");
    ASSERT_FALSE(input.empty());
    const std::string stream = path("torus.pmc");
    const JsonValue info = encode_and_inspect(input, stream);
    ASSERT_FALSE(info.is_null());
    const std::size_t count = info["lods"].as_array().size();
    const CommandRun run =
        pmc({"decode", stream, "-o", path("out.off"), "--lod", std::to_string(count)});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find(std::to_string(count) + " LODs"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(path("out.off")));
}

TEST_F(PmcCommand, UsageErrorsExitWithTwo) {
    const fs::path input = sample_file("torus");
    ASSERT_FALSE(input.empty());
    ASSERT_EQ(pmc({"encode", input.string(), "-o", path("t.pmc")}).exit_code, 0);
    const std::vector<std::vector<std::string>> cases = {
        {},
        {"frobnicate"},
        {"encode", input.string()},
        {"encode", "-o", path("x.pmc")},
        {"decode", path("t.pmc"), "-o", path("out.stl")},
        {"decode", path("t.pmc"), "-o", path("out.off"), "--max-bytes", "12q"},
        {"decode", path("t.pmc"), "-o", path("out.off"), "--max-bytes", "-1"},
        {"decode", path("t.pmc"), "-o", path("out.off"), "--lod", "-1"},
        {"decode", path("t.pmc"), "-o", path("out.off"), "--lod", "1", "--max-bytes", "1k"},
        {"info"},
    };
    for (const auto& args : cases) {
        std::string line;
        for (const auto& arg : args)
            line += arg + " ";
        SCOPED_TRACE(line);
        const CommandRun run = pmc(args);
        EXPECT_EQ(run.exit_code, 2) << run.err;
        EXPECT_FALSE(run.err.empty());
        EXPECT_FALSE(fs::exists(path("out.off")));
        EXPECT_FALSE(fs::exists(path("out.stl")));
        EXPECT_FALSE(fs::exists(path("x.pmc")));
    }
}

TEST_F(PmcCommand, HelpExitsWithZero) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"--help"}, std::vector<std::string>{"decode", "--help"}}) {
        const CommandRun run = pmc(args);
        EXPECT_EQ(run.exit_code, 0) << run.err;
        EXPECT_NE(run.out.find("Usage"), std::string::npos) << run.out;
    }
    EXPECT_NE(pmc({"decode", "--help"}).out.find("--max-bytes"), std::string::npos);
}

}  // namespace
}  // namespace pmc::test

// pmc encode, decode, info and sample: thin commands over the codec and the mesh files.

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <span>
#include <string>
#include <system_error>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>

#include "attribute_options.hpp"
#include "commands.hpp"
#include "distortion_format.hpp"
#include "file_warnings.hpp"
#include "json_writer.hpp"
#include "lod_choice.hpp"
#include "pmc/codec/attribute_names.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/triangulate.hpp"
#include "pmc/io/byte_size.hpp"
#include "pmc/io/file.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/printable.hpp"
#include "pmc/io/synthetic.hpp"
#include "pmc/parallel/tbb_concurrency.hpp"
#include "thread_option.hpp"

namespace pmc::cli {

namespace {

namespace fs = std::filesystem;

// --- Shared helpers --------------------------------------------------------------------------

// The error with `path` in front, unless its message names the path already (the mesh readers
// do).
Error naming(const Error& error, const fs::path& path) {
    if (error.message.find(path.string()) != std::string::npos)
        return error;
    return error.with_context(path.string());
}

template <typename T>
T value_or_fail(Result<T> result, const fs::path& path, int exit_code = k_exit_failure) {
    if (!result.ok())
        throw CommandError(naming(result.error(), path), exit_code);
    return std::move(result).value();
}

void check_or_fail(const Status& status, const fs::path& path) {
    if (!status.ok())
        throw CommandError(naming(status.error(), path));
}

struct StreamFile {
    codec::StreamInfo info;
    std::uint64_t file_bytes = 0;
};

// The stream's header and LOD entries, read from as few bytes of the file as they need: the
// header (past the first 4 KiB in steps four times larger, as header_size() asks), then each
// LOD's entry at the end of the LOD before it, a few bytes each, never a chunk. The walk ends
// at the file's end (a prefix lists the LODs whose entries it holds), or at the first LOD that
// `enough` accepts, so a reader choosing a LOD reads nothing past it; no byte at or past
// `byte_limit` is read.
Result<StreamFile> read_stream_info(const fs::path& path,
                                    const std::function<bool(const codec::LodInfo&)>& enough = {},
                                    std::uint64_t byte_limit = UINT64_MAX) {
    PMC_TRY_ASSIGN(const io::InputFile file, io::InputFile::open(path));
    const std::uint64_t file_bytes = std::min(file.info().size, byte_limit);
    std::vector<std::uint8_t> bytes;
    const auto read = [&](std::uint64_t offset, std::uint64_t count) -> Status {
        bytes.resize(static_cast<std::size_t>(std::min(count, file_bytes - offset)));
        PMC_TRY_ASSIGN(const std::uint64_t got, file.read_at(offset, bytes));
        bytes.resize(static_cast<std::size_t>(got));
        return {};
    };
    for (std::uint64_t want = 4096;; want *= 4) {
        PMC_TRY(read(0, want));
        const Result<std::uint64_t> needed = codec::header_size(bytes);
        if (needed.ok() || needed.error().code != ErrorCode::truncated_stream ||
            bytes.size() < want)
            break;
    }
    PMC_TRY_ASSIGN(codec::LodTableReader table, codec::LodTableReader::start(bytes));
    constexpr std::uint64_t k_entry_window = 16;
    while (!table.done() && table.next_offset() < file_bytes) {
        const std::uint64_t offset = table.next_offset();
        Status s;
        for (std::uint64_t window = k_entry_window;; window += k_entry_window) {
            PMC_TRY(read(offset, window));
            s = table.read_next(bytes);
            if (s.ok() || s.error().code != ErrorCode::truncated_stream || bytes.size() < window)
                break;
        }
        if (!s.ok()) {
            if (s.error().code == ErrorCode::truncated_stream)
                break;  // the file ends inside an entry: a prefix
            return s.error();
        }
        if (table.info().lods.back().byte_end > file_bytes) {
            codec::StreamInfo info = table.info();
            info.lods.pop_back();  // the file ends inside this LOD's chunk
            return StreamFile{std::move(info), file_bytes};
        }
        if (enough && enough(table.info().lods.back()))
            break;
    }
    if (table.info().lods.empty()) {
        return make_error(ErrorCode::truncated_stream,
                          "the file ends before its base mesh is complete (" +
                              std::to_string(file_bytes) + " bytes)");
    }
    return StreamFile{table.info(), file_bytes};
}

std::string yes_no(bool flag) {
    return flag ? "yes" : "no";
}

// Three significant digits, for figures that are estimates.
std::string shortest_of(double number) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", number);
    return text;
}

// The shortest text that reads back as the same double.
std::string shortest(double number) {
    std::array<char, 32> buffer{};
    const auto end = std::to_chars(buffer.data(), buffer.data() + buffer.size(), number).ptr;
    return std::string(buffer.data(), end);
}

// --- encode ----------------------------------------------------------------------------------

struct EncodeArgs {
    std::string input;
    std::string output;
    int bits = codec::k_default_bits;
    bool no_lifting = false;
    bool no_curvature_prediction = false;
    bool no_connectivity_prediction = false;
    bool adaptive_quantization = false;
    bool no_distortion = false;
    bool plain_decimation = false;
    bool exact_positions = false;
    unsigned threads = 0;
    AttributePrecision attributes;
};

void run_encode(const EncodeArgs& args) {
    const fs::path input = args.input;
    const fs::path output = args.output;
    const io::MeshContents contents = value_or_fail(io::read_mesh_contents(input), input);
    warn_loss(std::cerr, input.string(), Loss::not_kept, contents.not_kept);
    const Mesh& mesh = contents.mesh;
    codec::EncodeOptions options;
    options.bits = args.bits;
    options.lifting = !args.no_lifting;
    options.curvature_prediction = !args.no_curvature_prediction;
    options.connectivity_prediction = !args.no_connectivity_prediction;
    options.adaptive_quantization = args.adaptive_quantization;
    options.measure_distortion = !args.no_distortion;
    const parallel::EncodeThreads threads(args.threads);
    options.concurrency = threads.concurrency();
    options.error_driven_decimation = !args.plain_decimation;
    options.exact_positions = args.exact_positions;
    apply_attribute_precision(args.attributes, options);
    const codec::Encoded encoded = value_or_fail(codec::encode(mesh, options), input);
    check_or_fail(io::write_file_atomically(output, encoded.bytes), output);

    const double bits_per_vertex =
        mesh.vertex_count() == 0 ? 0.0 : 8.0 * encoded.bytes.size() / mesh.vertex_count();
    std::cout << io::printable(input.string()) << " -> " << io::printable(output.string()) << ": "
              << mesh.vertex_count() << " vertices, " << mesh.face_count() << " faces, "
              << encoded.info.lods.size() << " LODs, " << encoded.bytes.size() << " bytes ("
              << std::fixed << std::setprecision(2) << bits_per_vertex << " bits/vertex)\n";
}

void add_encode(CLI::App& app) {
    auto args = std::make_shared<EncodeArgs>();
    CLI::App* command =
        app.add_subcommand("encode", "Compress a mesh file (OFF, OBJ, PLY) into a .pmc stream");
    command->add_option("input", args->input, "Mesh file to encode")->required();
    command->add_option("-o,--output", args->output, "The .pmc file to write")->required();
    command->add_option("--bits", args->bits, "Quantization bits per axis")
        ->check(CLI::Range(codec::k_min_bits, codec::k_max_bits))
        ->capture_default_str();
    command->add_flag("--no-lifting", args->no_lifting, "Disable the wavelet lifting (5.1)");
    command->add_flag("--no-curvature-prediction", args->no_curvature_prediction,
                      "Disable the curvature prediction (4.2)");
    command->add_flag("--no-connectivity-prediction", args->no_connectivity_prediction,
                      "Disable the connectivity prediction (4.1)");
    command->add_flag("--adaptive-quantization", args->adaptive_quantization,
                      "Enable adaptive quantization (5.2)");
    command->add_flag("--no-distortion", args->no_distortion,
                      "Do not measure and store each LOD's distance to the input");
    command->add_flag("--plain-decimation", args->plain_decimation,
                      "Decimate in the conquest's order alone, without keeping the vertices "
                      "whose removal costs most for coarser LODs");
    command->add_flag("--exact-positions", args->exact_positions,
                      "The full stream restores every coordinate bit for bit (the LODs before it "
                      "stay on the grid)");
    add_thread_option(*command, args->threads);
    add_attribute_options(*command, args->attributes);
    command->callback([args] { run_encode(*args); });
}

// --- decode ----------------------------------------------------------------------------------

struct DecodeArgs {
    std::string input;
    std::string output;
    std::uint32_t lod = 0;
    std::string max_bytes;
    double max_error = 0;
    bool hausdorff = false;
    bool triangulate = false;
    bool no_attributes = false;
    CLI::Option* lod_option = nullptr;
    CLI::Option* max_bytes_option = nullptr;
    CLI::Option* max_error_option = nullptr;
};

// Checks the request against the LOD table before any decoding, for a precise message. A byte
// budget that ends before the table can only hold the base mesh, which decode() checks itself.
void check_lod_request(std::span<const std::uint8_t> prefix, const LodCriterion& criterion,
                       const fs::path& input) {
    Result<codec::StreamInfo> info = codec::inspect(prefix);
    if (!info.ok() && info.error().code == ErrorCode::truncated_stream &&
        std::holds_alternative<ByteBudget>(criterion)) {
        return;
    }
    (void)value_or_fail(choose_lod(value_or_fail(std::move(info), input), criterion), input);
}

// --max-error: the LOD entries, read one by one up to the first LOD within the error (or to
// the byte budget), name the LOD, and only its prefix is read and decoded.
std::vector<std::uint8_t> read_lod_for_error(const DecodeArgs& args, const fs::path& input,
                                             codec::DecodeLimits& limits) {
    ErrorBudget budget{args.max_error, args.hausdorff ? ErrorMeasure::hausdorff : ErrorMeasure::rms,
                       std::nullopt};
    if (args.max_bytes_option->count() > 0)
        budget.bytes = value_or_fail(io::parse_byte_size(args.max_bytes), input, k_exit_usage);
    const auto within = [&](const codec::LodInfo& lod) {
        return lod.distortion &&
               (budget.measure == ErrorMeasure::rms ? lod.distortion->rms
                                                    : lod.distortion->hausdorff) <= budget.max;
    };
    // With a byte budget every entry within it is read (the finest LOD that fits is wanted);
    // only when that LOD misses the error do the entries past it say which LOD would meet it.
    codec::StreamInfo info = value_or_fail(budget.bytes ? read_stream_info(input, {}, *budget.bytes)
                                                        : read_stream_info(input, within),
                                           input)
                                 .info;
    if (budget.bytes && !info.complete() && !choose_lod(info, budget).ok())
        info = value_or_fail(read_stream_info(input, within), input).info;
    limits.max_lod = value_or_fail(choose_lod(info, budget), input);
    return value_or_fail(io::read_leading_bytes(input, info.lods[limits.max_lod].byte_end), input);
}

void run_decode(const DecodeArgs& args) {
    const fs::path input = args.input;
    const fs::path output = args.output;
    (void)value_or_fail(io::format_from_path(output), output, k_exit_usage);

    codec::DecodeLimits limits;
    limits.attributes = !args.no_attributes;
    std::vector<std::uint8_t> prefix;
    if (args.max_error_option->count() > 0) {
        prefix = read_lod_for_error(args, input, limits);
    } else if (args.max_bytes_option->count() > 0) {
        // Progressive decoding: only the leading bytes are read, as a reader that fetched or
        // received just a prefix of the stream would have them.
        const std::uint64_t budget =
            value_or_fail(io::parse_byte_size(args.max_bytes), input, k_exit_usage);
        prefix = value_or_fail(io::read_leading_bytes(input, budget), input);
        if (prefix.size() == budget)
            check_lod_request(prefix, ByteBudget{budget}, input);
    } else {
        prefix = value_or_fail(io::read_leading_bytes(input), input);
        if (args.lod_option->count() > 0) {
            check_lod_request(prefix, LodIndex{args.lod}, input);
            limits.max_lod = args.lod;
        }
    }
    const codec::Decoded decoded = value_or_fail(codec::decode(prefix, limits), input);
    const Mesh mesh = args.triangulate
                          ? codec::triangulate(decoded.mesh, codec::Triangulation::surface)
                          : decoded.mesh;
    const Result<io::MeshFormat> format = io::format_from_path(output);
    if (format.ok())
        warn_loss(std::cerr, output.string(), Loss::not_written, io::not_written(mesh, *format));
    check_or_fail(io::write_mesh_file(mesh, output), output);

    std::cerr << io::printable(input.string()) << ": decoded LOD " << decoded.lod << " of "
              << decoded.lod_count << " (0.." << decoded.lod_count - 1 << ") from " << prefix.size()
              << " bytes: " << mesh.vertex_count() << " vertices, " << mesh.face_count()
              << (args.triangulate ? " triangles" : " faces")
              << (decoded.complete ? ", full resolution" : "");
    if (decoded.lod < decoded.info.lods.size() && decoded.info.lods[decoded.lod].distortion) {
        const codec::SurfaceDistance& d = *decoded.info.lods[decoded.lod].distortion;
        std::cerr << "; distance to the input: RMS " << shortest_of(d.rms) << ", max "
                  << shortest_of(d.hausdorff) << " of the bounding-box diagonal";
    }
    std::cerr << '\n';
}

void add_decode(CLI::App& app) {
    auto args = std::make_shared<DecodeArgs>();
    CLI::App* command = app.add_subcommand(
        "decode", "Decode a .pmc stream (or its first bytes) into a mesh file (OFF, OBJ, PLY)");
    command->add_option("input", args->input, "The .pmc file to decode")->required();
    command->add_option("-o,--output", args->output, "Mesh file to write (.off, .obj or .ply)")
        ->required();
    args->lod_option = command->add_option("--lod", args->lod, "Decode up to this LOD index");
    const CLI::Validator byte_size(
        [](std::string& text) {
            const auto size = io::parse_byte_size(text);
            return size.ok() ? std::string() : size.error().message;
        },
        "SIZE");
    args->max_bytes_option =
        command
            ->add_option("--max-bytes", args->max_bytes,
                         "Read only this many leading bytes (50k = 50,000, 50Ki = 51,200; "
                         "M, Mi, G, Gi) and decode the finest LOD they hold")
            ->check(byte_size);
    args->max_error_option =
        command
            ->add_option("--max-error", args->max_error,
                         "The coarsest LOD whose stored RMS distance to the input (relative "
                         "to the bounding-box diagonal) is at most this; with --max-bytes, "
                         "the finest LOD within the bytes, which must meet it")
            ->check(CLI::PositiveNumber);
    command->add_flag("--hausdorff", args->hausdorff,
                      "--max-error bounds the maximum distance instead of the RMS");
    command->add_flag("--triangulate", args->triangulate,
                      "Write the LOD's polygons as triangles that follow the surface");
    command->add_flag("--no-attributes", args->no_attributes,
                      "Decode the geometry alone, without the stream's attributes and metadata "
                      "lines");
    args->lod_option->excludes(args->max_bytes_option);
    args->lod_option->excludes(args->max_error_option);
    command->callback([args] { run_decode(*args); });
}

// --- info ------------------------------------------------------------------------------------

struct InfoArgs {
    std::string input;
    bool json = false;
};

void write_attributes_json(JsonWriter& json, const codec::StreamInfo& info) {
    json.key("attributes");
    json.begin_array();
    for (const codec::AttributeInfo& attribute : info.attributes) {
        json.begin_object();
        json.field("name", attribute.name);
        json.field("meaning", codec::meaning_name(attribute.meaning));
        json.field("scope", codec::scope_name(attribute.scope));
        json.field("type", codec::scalar_type_name(attribute.type));
        json.field("components", attribute.components);
        json.field("coding", codec::coding_name(attribute.coding));
        json.field("bits", attribute.bits);
        json.field("progressive", attribute.progressive);
        json.end_object();
    }
    json.end_array();
    json.field("metadata_lines", static_cast<std::uint64_t>(info.metadata_lines));
}

void write_info_json(const codec::StreamInfo& info, const fs::path& input,
                     std::uint64_t file_bytes) {
    JsonWriter json(std::cout);
    json.begin_object();
    json.field("file", input.string());
    json.field("file_bytes", file_bytes);
    json.field("format_version", info.format_version);
    json.field("bits", info.options.bits);
    json.key("options");
    json.begin_object();
    json.field("bits", info.options.bits);
    json.field("lifting", info.options.lifting);
    json.field("curvature_prediction", info.options.curvature_prediction);
    json.field("connectivity_prediction", info.options.connectivity_prediction);
    json.field("adaptive_quantization", info.options.adaptive_quantization);
    json.field("distortion", info.options.measure_distortion);
    json.field("exact_positions", info.options.exact_positions);
    json.field("attribute_bits", info.options.attribute_bits);
    json.field("normal_bits", info.options.normal_bits);
    json.field("exact_attributes", info.options.exact_attributes);
    json.end_object();
    json.key("bbox_min");
    json.begin_array();
    for (double coordinate : info.bbox_min)
        json.value(coordinate);
    json.end_array();
    json.field("step", info.step);
    json.field("vertices", info.vertices);
    json.field("faces", info.faces);
    json.field("first_convex_lod", info.first_convex_lod);
    json.field("lod_count", info.lod_count);
    json.field("complete", info.complete());
    if (info.complete())
        json.field("total_bytes", info.total_bytes());
    json.key("lods");
    json.begin_array();
    for (std::size_t k = 0; k < info.lods.size(); ++k) {
        const codec::LodInfo& lod = info.lods[k];
        json.begin_object();
        json.field("index", std::uint64_t{k});
        json.field("bytes", lod.byte_end);
        json.field("vertices", lod.vertices);
        json.field("faces", lod.faces);
        json.field("all_convex", lod.all_convex);
        json.field("restores_input", lod.restores_input);
        json.field("attribute_bytes", lod.attribute_bytes);
        write_distortion_fields(json, lod.distortion);
        json.end_object();
    }
    json.end_array();
    write_attributes_json(json, info);
    json.end_object();
}

// "8 bits, octahedral" or "exact": how the stream codes one attribute.
std::string coding_text(const codec::AttributeInfo& attribute) {
    const bool gridded = attribute.coding == codec::AttributeCoding::quantized ||
                         attribute.coding == codec::AttributeCoding::octahedral;
    return std::string(codec::coding_name(attribute.coding)) +
           (gridded ? " " + std::to_string(attribute.bits) + " bits" : "");
}

void write_attributes_text(std::ostream& out, const codec::StreamInfo& info) {
    out << "  attributes: " << info.attributes.size() << ", metadata lines: " << info.metadata_lines
        << '\n';
    for (const codec::AttributeInfo& attribute : info.attributes) {
        out << "    " << io::printable(attribute.name) << ": "
            << codec::meaning_name(attribute.meaning) << ", per "
            << codec::scope_name(attribute.scope) << ", " << attribute.components << " x "
            << codec::scalar_type_name(attribute.type) << ", " << coding_text(attribute) << ", "
            << (attribute.progressive ? "every LOD" : "last LOD only") << '\n';
    }
}

void write_info_text(const codec::StreamInfo& info, const fs::path& input,
                     std::uint64_t file_bytes) {
    std::ostream& out = std::cout;
    const codec::EncodeOptions& options = info.options;
    out << io::printable(input.string()) << ": pmc stream, format version " << info.format_version
        << ", " << file_bytes << " bytes";
    if (info.complete())
        out << " (complete)\n";
    else
        out << " (a prefix) holding " << info.lods.size() << " of its " << info.lod_count
            << " LODs\n";
    out << "  quantization: " << options.bits << " bits, step " << shortest(info.step)
        << ", origin (" << shortest(info.bbox_min[0]) << ", " << shortest(info.bbox_min[1]) << ", "
        << shortest(info.bbox_min[2]) << ")\n";
    out << "  options: lifting " << yes_no(options.lifting) << ", curvature prediction "
        << yes_no(options.curvature_prediction) << ", connectivity prediction "
        << yes_no(options.connectivity_prediction) << ", adaptive quantization "
        << yes_no(options.adaptive_quantization) << ", exact positions "
        << yes_no(options.exact_positions) << '\n';
    out << "  full resolution: " << info.vertices << " vertices, " << info.faces << " faces\n";
    write_attributes_text(out, info);
    out << "  first all-convex LOD: " << info.first_convex_lod << '\n';
    out << "  " << std::setw(5) << "LOD" << std::setw(14) << "byte end" << std::setw(12)
        << "vertices" << std::setw(12) << "faces" << std::setw(8) << "convex" << std::setw(10)
        << "rms" << std::setw(10) << "max" << std::setw(12) << "attr bytes" << '\n';
    for (std::size_t k = 0; k < info.lods.size(); ++k) {
        const codec::LodInfo& lod = info.lods[k];
        out << "  " << std::setw(5) << k << std::setw(14) << lod.byte_end << std::setw(12)
            << lod.vertices << std::setw(12) << lod.faces << std::setw(8) << yes_no(lod.all_convex)
            << distortion_cells(lod.distortion, 10) << std::setw(12) << lod.attribute_bytes
            << (lod.restores_input ? "  restores the input (stitches, loose faces, lines, points)"
                                   : "")
            << '\n';
    }
    out << "  rms, max: each LOD's distance to the input, relative to its bounding-box diagonal"
        << (info.options.measure_distortion ? "" : " (not measured: encoded with --no-distortion)")
        << "; attr bytes: of the LOD's chunk, the attributes' share\n";
}

void run_info(const InfoArgs& args) {
    const fs::path input = args.input;
    const StreamFile stream = value_or_fail(read_stream_info(input), input);
    if (args.json) {
        write_info_json(stream.info, input, stream.file_bytes);
    } else {
        write_info_text(stream.info, input, stream.file_bytes);
    }
}

void add_info(CLI::App& app) {
    auto args = std::make_shared<InfoArgs>();
    CLI::App* command = app.add_subcommand("info", "Print a .pmc stream's header and LOD table");
    command->add_option("input", args->input, "The .pmc file")->required();
    command->add_flag("--json", args->json, "Print a JSON object instead of text");
    command->callback([args] { run_info(*args); });
}

// --- sample ----------------------------------------------------------------------------------

struct SampleArgs {
    std::string directory;
    bool large = false;
};

void run_sample(const SampleArgs& args) {
    const fs::path directory = args.directory;
    std::error_code error;
    fs::create_directories(directory, error);
    if (error) {
        throw CommandError(
            make_error(ErrorCode::io_error,
                       directory.string() + ": cannot create the directory: " + error.message()));
    }
    // The formats take turns, so the samples exercise every reader.
    constexpr io::MeshFormat k_formats[] = {io::MeshFormat::off, io::MeshFormat::obj,
                                            io::MeshFormat::ply};
    const std::vector<io::synthetic::NamedMesh> samples =
        args.large ? io::synthetic::large_meshes() : io::synthetic::sample_meshes();
    for (std::size_t k = 0; k < samples.size(); ++k) {
        const io::synthetic::NamedMesh& sample = samples[k];
        const fs::path path =
            directory / (sample.name + "." + io::format_name(k_formats[k % std::size(k_formats)]));
        check_or_fail(io::write_mesh_file(sample.mesh, path), path);
        std::cout << io::printable(path.string()) << ": " << sample.mesh.vertex_count()
                  << " vertices, " << sample.mesh.face_count() << " faces\n";
    }
}

void add_sample(CLI::App& app) {
    auto args = std::make_shared<SampleArgs>();
    CLI::App* command = app.add_subcommand(
        "sample", "Write the sample meshes (generated, varied polygon meshes) into a directory");
    command->add_option("directory", args->directory, "Directory to write (created if needed)")
        ->required();
    command->add_flag("--large", args->large,
                      "Write instead meshes of over a million faces, for pmc bench");
    command->callback([args] { run_sample(*args); });
}

}  // namespace

void register_codec_commands(CLI::App& app) {
    add_encode(app);
    add_decode(app);
    add_info(app);
    add_sample(app);
}

}  // namespace pmc::cli

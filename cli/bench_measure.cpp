#include "bench_measure.hpp"

#include "pmc/codec/codec.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/parallel/tbb_concurrency.hpp"
#include "pmc/storage/draco_baseline.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <ctime>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace pmc::cli {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

void record_mesh_shape(const Mesh& mesh, BenchRow& row) {
    row.read = true;
    row.vertices = mesh.vertex_count();
    row.faces = mesh.face_count();
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
        ++row.face_degrees[static_cast<std::uint32_t>(mesh.face_degree(f))];
    row.added_edges = fan_triangulation_edge_flags(mesh);
    row.polygon_restore_bytes = added_edge_flag_bytes(row.added_edges);
}

enum class WithoutDistortion { skip, time };

// The process's CPU time so far, every thread's, in seconds.
double process_cpu_seconds() {
    return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

// Encodes `runs` times, each encode's time and CPU time into `times` and `cpu_times`; the first
// stream into `first` (the stream is deterministic). `step` names a failure.
std::optional<std::string> time_encodes(const Mesh& mesh, const codec::EncodeOptions& options,
                                        int runs, const std::string& step,
                                        std::vector<double>& times, std::vector<double>& cpu_times,
                                        std::optional<codec::Encoded>& first) {
    for (int run = 0; run < runs; ++run) {
        const auto start = Clock::now();
        const double cpu_start = process_cpu_seconds();
        Result<codec::Encoded> result = codec::encode(mesh, options);
        times.push_back(seconds_since(start));
        cpu_times.push_back(process_cpu_seconds() - cpu_start);
        if (!result.ok())
            return describe_failure(step, result.error());
        if (!first)
            first = std::move(result).value();
    }
    return std::nullopt;
}

// Encodes `options.runs` times (the stream is deterministic, so the first is kept), then decodes
// the stream as often and checks the result is the whole mesh; with WithoutDistortion::time,
// also encodes as often without the distortion measurement.
std::optional<std::string> measure_pmc(const Mesh& mesh, const BenchOptions& options,
                                       WithoutDistortion without, PmcMeasure& out) {
    codec::EncodeOptions encode_options;
    encode_options.bits = options.bits;
    encode_options.exact_positions = options.exact_positions;
    encode_options.concurrency = &parallel::tbb_concurrency();  // as pmc encode runs
    apply_attribute_precision(options.attributes, encode_options);
    std::optional<codec::Encoded> encoded;
    std::vector<double> encode_times, encode_cpu_times, decode_times;
    if (auto error = time_encodes(mesh, encode_options, options.runs, "pmc encode", encode_times,
                                  encode_cpu_times, encoded))
        return error;
    for (int run = 0; run < options.runs; ++run) {
        const auto start = Clock::now();
        const Result<codec::Decoded> decoded = codec::decode(encoded->bytes);
        decode_times.push_back(seconds_since(start));
        if (!decoded.ok())
            return describe_failure("pmc decode", decoded.error());
        if (!decoded->complete || decoded->mesh.vertex_count() != mesh.vertex_count() ||
            decoded->mesh.face_count() != mesh.face_count()) {
            return "pmc decode: got " + std::to_string(decoded->mesh.vertex_count()) +
                   " vertices and " + std::to_string(decoded->mesh.face_count()) +
                   " faces back, expected " + std::to_string(mesh.vertex_count()) + " and " +
                   std::to_string(mesh.face_count());
        }
    }
    if (without == WithoutDistortion::time) {
        encode_options.measure_distortion = false;
        std::optional<codec::Encoded> plain;
        std::vector<double> plain_times, plain_cpu_times;
        if (auto error =
                time_encodes(mesh, encode_options, options.runs, "pmc encode without distortion",
                             plain_times, plain_cpu_times, plain))
            return error;
        out.bytes_without_distortion = plain ? plain->bytes.size() : 0;
        out.encode_seconds_without_distortion = median(std::move(plain_times));
        out.encode_cpu_seconds_without_distortion = median(std::move(plain_cpu_times));
    }
    out.lods = static_cast<std::uint32_t>(encoded->info.lods.size());
    out.bytes = encoded->bytes.size();
    out.stats = encoded->stats;
    out.encode_seconds = median(std::move(encode_times));
    out.encode_cpu_seconds = median(std::move(encode_cpu_times));
    out.decode_seconds = median(std::move(decode_times));
    return std::nullopt;
}

// Runs `compress` (which returns a Result<storage::DracoSize>) `runs` times: the size is
// deterministic, the times are medians. `step` names a failure.
template <typename Compress>
std::optional<std::string> repeat_draco(int runs, const std::string& step, DracoMeasure& out,
                                        const Compress& compress) {
    std::vector<double> encode_times, decode_times;
    for (int run = 0; run < runs; ++run) {
        const Result<storage::DracoSize> size = compress();
        if (!size.ok())
            return describe_failure(step, size.error());
        out.bytes = size->bytes;
        encode_times.push_back(size->encode_seconds);
        decode_times.push_back(size->decode_seconds);
    }
    out.encode_seconds = median(std::move(encode_times));
    out.decode_seconds = median(std::move(decode_times));
    return std::nullopt;
}

std::optional<std::string> measure_draco(const Mesh& mesh, const BenchOptions& options, int level,
                                         DracoMeasure& out) {
    out.level = level;
    return repeat_draco(options.runs, "draco level " + std::to_string(level), out,
                        [&] { return storage::draco_compressed_size(mesh, options.bits, level); });
}

std::optional<std::string> measure_with_attributes(const Mesh& mesh, const BenchOptions& options,
                                                   AttributeMeasure& out) {
    if (auto error = measure_pmc(mesh, options, WithoutDistortion::skip, out.pmc))
        return "with attributes: " + *error;
    storage::DracoAttributeOptions draco_options;
    draco_options.position_bits = options.bits;
    draco_options.attribute_bits = options.attributes.attribute_bits;
    draco_options.normal_bits = options.attributes.normal_bits;
    draco_options.floats = options.attributes.exact ? storage::FloatAttributes::exact
                                                    : storage::FloatAttributes::quantized;
    draco_options.compression_level = k_bench_reference_draco_level;
    out.draco.level = k_bench_reference_draco_level;
    const std::string step =
        "draco level " + std::to_string(k_bench_reference_draco_level) + " with attributes";
    return repeat_draco(options.runs, step, out.draco, [&]() -> Result<storage::DracoSize> {
        PMC_TRY_ASSIGN(storage::DracoAttributeSize size,
                       storage::draco_attribute_size(mesh, draco_options));
        out.in_draco = std::move(size.attributes);
        return size.size;
    });
}

// The mesh as a positions-only file would hold it.
Mesh without_attributes(const Mesh& mesh) {
    Mesh bare = mesh;
    bare.attributes.clear();
    bare.metadata.clear();
    return bare;
}

std::optional<std::string> measure_positions_only(const Mesh& mesh, const BenchOptions& options,
                                                  BenchRow& row) {
    if (auto error = measure_pmc(mesh, options, WithoutDistortion::time, row.pmc))
        return error;
    for (const int level : k_bench_draco_levels) {
        DracoMeasure draco;
        if (auto error = measure_draco(mesh, options, level, draco))
            return error;
        row.draco.push_back(draco);
    }
    return std::nullopt;
}

}  // namespace

const DracoMeasure& BenchRow::reference_draco() const {
    const auto found = std::find_if(draco.begin(), draco.end(), [](const DracoMeasure& d) {
        return d.level == k_bench_reference_draco_level;
    });
    assert(found != draco.end());
    return *found;
}

std::uint64_t BenchRow::draco_with_polygons_bytes() const {
    return reference_draco().bytes + polygon_restore_bytes;
}

double BenchRow::ratio() const {
    assert(!error);
    const std::uint64_t reference = draco_with_polygons_bytes();
    return reference == 0 ? 0.0 : static_cast<double>(pmc.bytes) / static_cast<double>(reference);
}

std::uint64_t BenchRow::draco_attributes_with_polygons_bytes() const {
    assert(with_attributes);
    return with_attributes->draco.bytes + polygon_restore_bytes;
}

double BenchRow::attribute_ratio() const {
    assert(!error && with_attributes);
    const std::uint64_t reference = draco_attributes_with_polygons_bytes();
    return reference == 0
               ? 0.0
               : static_cast<double>(with_attributes->pmc.bytes) / static_cast<double>(reference);
}

BenchRow measure_mesh(const std::filesystem::path& path, const std::string& label,
                      const BenchOptions& options) {
    assert(options.runs >= 1);
    BenchRow row;
    row.path = path;
    row.label = label;
    Result<Mesh> mesh = io::read_mesh_file(path);
    if (!mesh.ok()) {
        row.error = describe_failure("read", mesh.error());
        return row;
    }
    record_mesh_shape(*mesh, row);
    row.attribute_count = mesh->attributes.size();
    if (row.attribute_count == 0 && mesh->metadata.empty()) {
        row.error = measure_positions_only(*mesh, options, row);
        return row;
    }
    if ((row.error = measure_positions_only(without_attributes(*mesh), options, row)))
        return row;
    if (row.attribute_count > 0) {
        AttributeMeasure measure;
        if ((row.error = measure_with_attributes(*mesh, options, measure)))
            return row;
        row.with_attributes = std::move(measure);
    }
    return row;
}

std::string describe_failure(const std::string& step, const Error& error) {
    return step + " (" + error_code_name(error.code) + "): " + error.message;
}

double median(std::vector<double> values) {
    if (values.empty())
        return 0.0;
    const std::size_t middle = values.size() / 2;
    std::nth_element(values.begin(), values.begin() + middle, values.end());
    if (values.size() % 2 == 1)
        return values[middle];
    const double upper = values[middle];
    const double lower = *std::max_element(values.begin(), values.begin() + middle);
    return (lower + upper) / 2.0;
}

}  // namespace pmc::cli

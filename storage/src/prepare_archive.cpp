// prepare_archive: the heavy, pure half of archiving (read, parse, encode, Draco baseline).
// Apart from archiver.cpp because it is the only part that needs the encoder.
#include <chrono>
#include <exception>

#include "pmc/io/mesh_file.hpp"
#include "pmc/storage/archiver.hpp"
#include "pmc/storage/draco_baseline.hpp"

namespace pmc::storage {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

std::vector<std::uint64_t> degree_histogram(const Mesh& mesh) {
    std::vector<std::uint64_t> histogram;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const std::size_t degree = mesh.face_degree(f);
        if (degree >= histogram.size()) {
            histogram.resize(degree + 1, 0);
        }
        ++histogram[degree];
    }
    return histogram;
}

void measure_draco(const Mesh& mesh, int bits, PreparedArchive& prepared) {
    auto draco = draco_compressed_size(mesh, bits, k_draco_default_level);
    if (draco.ok()) {
        prepared.draco_bytes = draco->bytes;
        prepared.draco_encode_seconds = draco->encode_seconds;
        prepared.draco_decode_seconds = draco->decode_seconds;
    } else {
        prepared.draco_error = draco.error().message;
    }
}

// The steps of prepare_archive that can fail, in order; stops at the first error.
// Reads the whole file once: the stamp (fstat of the open file + XXH3 of these very bytes) and
// the parse then describe the same content even if the file changes meanwhile. The bytes are
// released before the encode.
Result<io::MeshContents> read_source(const ArchiveRequest& request, PreparedArchive& prepared) {
    PMC_TRY_ASSIGN(const io::MeshFormat format, io::format_from_path(request.source));
    prepared.input_format = io::format_name(format);
    PMC_TRY_ASSIGN(const io::MeshFileBytes file,
                   io::read_mesh_bytes(request.source, {request.open, request.max_file_bytes}));
    prepared.stamp = stamp_of(file.bytes.view(), file.info);
    return io::parse_mesh_contents(file.bytes.view(), format, request.source.string());
}

Status prepare_steps(const ArchiveRequest& request, PreparedArchive& prepared) {
    PMC_TRY_ASSIGN(io::MeshContents contents, read_source(request, prepared));
    prepared.not_kept = std::move(contents.not_kept);
    const Mesh& mesh = contents.mesh;
    prepared.vertices = mesh.vertex_count();
    prepared.faces = mesh.face_count();
    prepared.degree_histogram = degree_histogram(mesh);
    const auto encode_start = Clock::now();
    auto encoded = codec::encode(mesh, request.options);
    prepared.encode_seconds = seconds_since(encode_start);
    if (!encoded.ok()) {
        // The codec knows no file names; the message must say which file was refused.
        const std::string& message = encoded.error().message;
        const std::string source = request.source.string();
        return message.find(source) == std::string::npos ? encoded.error().with_context(source)
                                                         : encoded.error();
    }
    prepared.encoded = std::move(encoded).value();
    if (request.draco_baseline) {
        measure_draco(mesh, request.options.bits, prepared);
    }
    return {};
}

}  // namespace

PreparedArchive prepare_archive(const ArchiveRequest& request) {
    const auto start = Clock::now();
    PreparedArchive prepared;
    prepared.request = request;
    try {
        Status status = prepare_steps(request, prepared);
        if (!status.ok()) {
            prepared.error = status.error();
            prepared.encoded.reset();
        }
    } catch (const std::bad_alloc&) {
        prepared.error = make_error(ErrorCode::limit_exceeded,
                                    request.source.string() + ": out of memory while archiving");
        prepared.encoded.reset();
    } catch (const std::exception& exception) {
        prepared.error =
            make_error(ErrorCode::internal, request.source.string() + ": " + exception.what());
        prepared.encoded.reset();
    }
    prepared.total_seconds = seconds_since(start);
    return prepared;
}

}  // namespace pmc::storage

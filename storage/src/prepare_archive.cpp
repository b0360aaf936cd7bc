// prepare_archive: the heavy, pure half of archiving (read, parse, encode, Draco baseline).
// Apart from archiver.cpp because it is the only part that needs the encoder.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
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

// Reads the whole file once: the stamp (fstat of the open file + XXH3 of these very bytes) and
// the parse then describe the same content even if the file changes meanwhile.
Result<std::string> read_source(const std::filesystem::path& path, SourceStamp& stamp) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        return make_error(errno == ENOENT ? ErrorCode::not_found : ErrorCode::io_error,
                          path.string() + ": cannot open: " + std::strerror(errno));
    }
    struct stat info {};
    std::string bytes;
    int error_number = 0;
    if (::fstat(fd, &info) != 0) {
        error_number = errno;
    } else {
        bytes.resize(static_cast<std::size_t>(info.st_size));
        std::size_t done = 0;
        while (done < bytes.size()) {
            const ssize_t got = ::read(fd, bytes.data() + done, bytes.size() - done);
            if (got < 0 && errno == EINTR) {
                continue;
            }
            if (got <= 0) {
                error_number = got < 0 ? errno : EIO;  // EIO: shrank while being read
                break;
            }
            done += static_cast<std::size_t>(got);
        }
    }
    ::close(fd);
    if (error_number != 0) {
        return make_error(ErrorCode::io_error,
                          path.string() + ": cannot read: " + std::strerror(error_number));
    }
    stamp.size = bytes.size();
    stamp.mtime_ns =
        static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1'000'000'000 + info.st_mtim.tv_nsec;
    stamp.content_hash = content_hash(bytes);
    return bytes;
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
Status prepare_steps(const ArchiveRequest& request, PreparedArchive& prepared) {
    PMC_TRY_ASSIGN(const io::MeshFormat format, io::format_from_path(request.source));
    prepared.input_format = io::format_name(format);
    PMC_TRY_ASSIGN(const std::string bytes, read_source(request.source, prepared.stamp));
    PMC_TRY_ASSIGN(const Mesh mesh, io::parse_mesh(bytes, format, request.source.string()));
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
            prepared.error = status.error().message;
            prepared.encoded.reset();
        }
    } catch (const std::bad_alloc&) {
        prepared.error = request.source.string() + ": out of memory while archiving";
        prepared.encoded.reset();
    } catch (const std::exception& exception) {
        prepared.error = request.source.string() + ": " + exception.what();
        prepared.encoded.reset();
    }
    prepared.total_seconds = seconds_since(start);
    return prepared;
}

}  // namespace pmc::storage

#include "pmc/storage/stream_store.hpp"

#include <xxhash.h>

#include <algorithm>
#include <system_error>
#include <utility>

#include "pmc/io/file.hpp"
#include "pmc/io/printable.hpp"

namespace pmc::storage {

namespace {

constexpr std::string_view k_suffix = ".pmc";
constexpr std::size_t k_hash_digits = 32;

Error not_a_location(std::string_view location) {
    return make_error(ErrorCode::invalid_argument,
                      io::quoted(location) + " is not a stream store location");
}

std::string location_for(std::span<const std::uint8_t> bytes) {
    const XXH128_hash_t hash = XXH3_128bits(bytes.data(), bytes.size());
    static constexpr char k_digits[] = "0123456789abcdef";
    std::string name(k_hash_digits, '0');
    std::uint64_t halves[2] = {hash.high64, hash.low64};
    for (std::size_t i = 0; i < k_hash_digits; ++i) {
        const std::uint64_t half = halves[i / 16];
        name[i] = k_digits[(half >> (60 - 4 * (i % 16))) & 0xf];
    }
    return name + std::string(k_suffix);
}

}  // namespace

bool StreamStore::is_location(std::string_view name) {
    if (name.size() != k_hash_digits + k_suffix.size() || !name.ends_with(k_suffix)) {
        return false;
    }
    return std::all_of(name.begin(), name.begin() + k_hash_digits,
                       [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

Result<StreamStore> StreamStore::open(const std::filesystem::path& directory,
                                      StreamStoreOptions options) {
    std::error_code ec;
    if (options.access == StoreAccess::read) {
        // A reader creates nothing: a store that does not exist yet simply holds no stream.
        return StreamStore(std::filesystem::absolute(directory, ec), std::move(options));
    }
    std::filesystem::create_directories(directory, ec);
    if (ec || !std::filesystem::is_directory(directory, ec)) {
        return make_error(ErrorCode::io_error, directory.string() +
                                                   ": cannot create the stream store: " +
                                                   (ec ? ec.message() : "not a directory"));
    }
    return StreamStore(std::filesystem::absolute(directory, ec), std::move(options));
}

Result<StoredStream> StreamStore::put(std::span<const std::uint8_t> bytes) {
    StoredStream stored;
    stored.location = location_for(bytes);
    stored.bytes = bytes.size();
    // Reuse an identical file; compare the bytes, not just the name, so that a damaged file or
    // a (128-bit) hash collision never makes a row point at the wrong stream.
    auto existing = size_of(stored.location);
    if (existing.ok() && *existing == bytes.size()) {
        auto held = read_prefix(stored.location, bytes.size());
        if (held.ok() && std::equal(held->begin(), held->end(), bytes.begin(), bytes.end())) {
            stored.reused = true;
            return stored;
        }
    }
    PMC_TRY(write_atomically(bytes, stored.location));
    return stored;
}

Status StreamStore::write_atomically(std::span<const std::uint8_t> bytes,
                                     const std::string& location) {
    io::AtomicWriteOptions options;
    options.mode = 0644;  // streams are read by others (pmc-get), written only by the archive
    options.before_rename = m_options.before_rename;
    return io::write_file_atomically(m_dir / location, bytes, options);
}

Result<std::vector<std::uint8_t>> StreamStore::read_prefix(std::string_view location,
                                                           std::uint64_t count,
                                                           std::uint64_t* bytes_read) const {
    if (bytes_read != nullptr)
        *bytes_read = 0;
    PMC_TRY_ASSIGN(const StreamReader reader, open_reader(location));
    // The catalog's count is checked against the file before any memory is taken for it.
    if (reader.size() < count) {
        return make_error(ErrorCode::truncated_stream,
                          reader.path().string() + ": holds " + std::to_string(reader.size()) +
                              " bytes, the catalog expects at least " + std::to_string(count));
    }
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(count));
    PMC_TRY(reader.read(0, bytes, bytes_read));
    return bytes;
}

Result<StreamReader> StreamStore::open_reader(std::string_view location) const {
    if (!is_location(location))
        return not_a_location(location);
    PMC_TRY_ASSIGN(io::InputFile file, io::InputFile::open(path_of(location)));
    return StreamReader(std::move(file));
}

Status StreamReader::read(std::uint64_t offset, std::span<std::uint8_t> out,
                          std::uint64_t* bytes_read) const {
    const Result<std::uint64_t> got = m_file.read_at(offset, out);
    if (bytes_read != nullptr)
        *bytes_read = got.ok() ? *got : 0;
    if (!got.ok())
        return got.error();
    if (*got != out.size()) {
        return make_error(ErrorCode::truncated_stream,
                          path().string() + ": holds " + std::to_string(offset + *got) +
                              " bytes, at least " + std::to_string(offset + out.size()) +
                              " were expected");
    }
    return {};
}

Result<std::uint64_t> StreamStore::size_of(std::string_view location) const {
    if (!is_location(location))
        return not_a_location(location);
    PMC_TRY_ASSIGN(const io::FileInfo info, io::regular_file_info(path_of(location)));
    return info.size;
}

bool StreamStore::contains(std::string_view location) const {
    return size_of(location).ok();
}

Status StreamStore::remove(std::string_view location) {
    if (!is_location(location))
        return not_a_location(location);
    PMC_TRY(io::remove_file(path_of(location)));
    return io::sync_directory(m_dir);
}

Result<CleanupReport> StreamStore::remove_unreferenced(const std::set<std::string>& referenced) {
    CleanupReport report;
    PMC_TRY_ASSIGN(const std::vector<std::string> streams, locations());
    for (const std::string& location : streams) {
        if (referenced.contains(location)) {
            continue;
        }
        const std::uint64_t bytes = size_of(location).ok() ? *size_of(location) : 0;
        PMC_TRY(io::remove_file(path_of(location)));
        report.removed_streams.push_back(location);
        report.bytes_freed += bytes;
    }
    PMC_TRY_ASSIGN(const std::vector<std::string> debris, temporaries());
    for (const std::string& name : debris) {
        const Result<io::FileInfo> info = io::regular_file_info(m_dir / name);
        PMC_TRY(io::remove_file(m_dir / name));
        report.removed_temporaries.push_back(name);
        report.bytes_freed += info.ok() ? info->size : 0;
    }
    if (!report.removed_streams.empty() || !report.removed_temporaries.empty()) {
        PMC_TRY(io::sync_directory(m_dir));
    }
    return report;
}

namespace {

Result<std::vector<std::string>> names_in(const std::filesystem::path& dir,
                                          bool (*keep)(std::string_view)) {
    std::vector<std::string> names;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        std::string name = it->path().filename().string();
        if (keep(name)) {
            names.push_back(std::move(name));
        }
    }
    if (ec) {
        return make_error(ErrorCode::io_error, dir.string() + ": cannot list: " + ec.message());
    }
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace

Result<std::vector<std::string>> StreamStore::locations() const {
    return names_in(m_dir, &StreamStore::is_location);
}

Result<std::vector<std::string>> StreamStore::temporaries() const {
    return names_in(m_dir, &io::is_temporary_name);
}

}  // namespace pmc::storage

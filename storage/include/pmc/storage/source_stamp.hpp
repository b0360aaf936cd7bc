#pragma once
// A source file's identity: size, modification time and XXH3-64 of its bytes. The catalog keeps
// the stamp of the last attempt at archiving a file, so an unchanged file is not redone.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"
#include "pmc/io/file.hpp"

namespace pmc::storage {

struct SourceStamp {
    std::uint64_t size = 0;
    std::int64_t mtime_ns = 0;       // nanoseconds since the epoch (st_mtim)
    std::uint64_t content_hash = 0;  // XXH3-64 (seed 0) of the file's bytes

    bool operator==(const SourceStamp&) const = default;
};

// Opens the file through the file layer (pmc/io/file.hpp, with `options`: no link followed,
// nothing but a regular file, beneath a root when asked) and hashes all of it in constant
// memory; size and mtime come from the open descriptor. Errors name the file.
Result<SourceStamp> stamp_file(const std::filesystem::path& path,
                               const io::OpenOptions& options = {});

// The stamp of bytes already read: XXH3-64 of `bytes`, size and mtime from `info`.
SourceStamp stamp_of(std::string_view bytes, const io::FileInfo& info);

// XXH3-64 of bytes in memory.
std::uint64_t content_hash(std::string_view bytes);

// 16 lowercase hex digits, and back (invalid_argument for anything else).
std::string hash_to_hex(std::uint64_t hash);
Result<std::uint64_t> hash_from_hex(std::string_view hex);

}  // namespace pmc::storage

#include "pmc/storage/source_stamp.hpp"

#include <xxhash.h>

#include <memory>

namespace pmc::storage {

namespace {

struct HashStateDeleter {
    void operator()(XXH3_state_t* state) const { XXH3_freeState(state); }
};

}  // namespace

Result<SourceStamp> stamp_file(const std::filesystem::path& path, const io::OpenOptions& options) {
    PMC_TRY_ASSIGN(const io::InputFile file, io::InputFile::open(path, options));
    std::unique_ptr<XXH3_state_t, HashStateDeleter> state(XXH3_createState());
    XXH3_64bits_reset(state.get());
    PMC_TRY(file.for_each_block([&](std::span<const std::uint8_t> block) {
        XXH3_64bits_update(state.get(), block.data(), block.size());
    }));
    SourceStamp stamp;
    stamp.size = file.info().size;
    stamp.mtime_ns = file.info().mtime_ns;
    stamp.content_hash = XXH3_64bits_digest(state.get());
    return stamp;
}

SourceStamp stamp_of(std::string_view bytes, const io::FileInfo& info) {
    return SourceStamp{info.size, info.mtime_ns, content_hash(bytes)};
}

std::uint64_t content_hash(std::string_view bytes) {
    return XXH3_64bits(bytes.data(), bytes.size());
}

std::string hash_to_hex(std::uint64_t hash) {
    static constexpr char k_digits[] = "0123456789abcdef";
    std::string hex(16, '0');
    for (int i = 15; i >= 0; --i) {
        hex[static_cast<std::size_t>(i)] = k_digits[hash & 0xf];
        hash >>= 4;
    }
    return hex;
}

Result<std::uint64_t> hash_from_hex(std::string_view hex) {
    if (hex.size() != 16) {
        return make_error(ErrorCode::invalid_argument,
                          "content hash \"" + std::string(hex) + "\" is not 16 hex digits");
    }
    std::uint64_t hash = 0;
    for (const char c : hex) {
        int digit = -1;
        if (c >= '0' && c <= '9') {
            digit = c - '0';
        } else if (c >= 'a' && c <= 'f') {
            digit = c - 'a' + 10;
        }
        if (digit < 0) {
            return make_error(ErrorCode::invalid_argument,
                              "content hash \"" + std::string(hex) + "\" is not lowercase hex");
        }
        hash = (hash << 4) | static_cast<std::uint64_t>(digit);
    }
    return hash;
}

}  // namespace pmc::storage

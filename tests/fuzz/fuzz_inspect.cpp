// libFuzzer target: codec::inspect(), header_size() and is_decodable_format() on hostile bytes,
// the header CRC rewritten so that mutations reach the header parser. What inspect() accepts
// must be a coherent list of LODs; header_size() must agree with it.
#include <cstdint>
#include <vector>

#include "fuzz_support.hpp"
#include "pmc/codec/codec.hpp"

namespace {

void inspect_and_check(const std::vector<std::uint8_t>& stream) {
    (void)pmc::codec::is_decodable_format(stream);
    const auto info = pmc::codec::inspect(stream);
    const auto size = pmc::codec::header_size(stream);
    // header_size() reads the header alone; inspect() the records as well, which may be
    // corrupt where the header is not.
    pmc::fuzz::check(size.ok() || !info.ok(), "inspect takes no stream header_size refuses");
    if (!info.ok())
        return;
    pmc::fuzz::check(pmc::codec::is_decodable_format(stream), "an inspected stream is decodable");
    pmc::fuzz::check(!info->lods.empty(), "an inspected stream has LODs");
    pmc::fuzz::check(*size == info->header_bytes, "LOD 0's record starts after the header");
    // The records follow each other within the bytes read (format.hpp).
    std::uint64_t end = *size;
    for (const pmc::codec::LodInfo& lod : info->lods) {
        pmc::fuzz::check(lod.byte_end > end, "LOD byte ends increase");
        end = lod.byte_end;
    }
    pmc::fuzz::check(end <= stream.size(), "the LODs lie within the bytes read");
    pmc::fuzz::check(info->lods.size() <= info->lod_count, "no more LODs than the header says");
    if (!info->complete())
        return;
    pmc::fuzz::check(end == stream.size(), "a complete stream ends with its last LOD");
    pmc::fuzz::check(info->lods.back().vertices == info->vertices, "last LOD has every vertex");
    pmc::fuzz::check(info->first_convex_lod < info->lods.size(), "first convex LOD in range");
    pmc::fuzz::check(info->step > 0, "a positive grid step");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> stream(data, data + size);
    inspect_and_check(stream);
    pmc::fuzz::rewrite_checksums(stream);
    inspect_and_check(stream);
    return 0;
}

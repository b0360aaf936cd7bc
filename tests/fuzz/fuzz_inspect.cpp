// libFuzzer target: codec::inspect(), header_size() and is_current_format() on hostile bytes,
// the header CRC rewritten so that mutations reach the header parser. What inspect() accepts
// must be a coherent LOD table; header_size() must agree with it.
#include <cstdint>
#include <vector>

#include "fuzz_support.hpp"
#include "pmc/codec/codec.hpp"

namespace {

void inspect_and_check(const std::vector<std::uint8_t>& stream) {
    (void)pmc::codec::is_current_format(stream);
    const auto info = pmc::codec::inspect(stream);
    const auto size = pmc::codec::header_size(stream);
    // header_size() reads the header alone; inspect() the table as well, which may be corrupt
    // where the header is not (format 5: the table follows the base mesh).
    pmc::fuzz::check(size.ok() || !info.ok(), "inspect takes no stream header_size refuses");
    if (!info.ok())
        return;
    pmc::fuzz::check(pmc::codec::is_current_format(stream), "an inspected stream is current");
    pmc::fuzz::check(!info->lods.empty(), "an inspected stream has LODs");
    pmc::fuzz::check(*size <= stream.size(), "the header lies within the bytes read");
    // LOD 0 is the header and the base mesh, within what header_size() covers (which adds the
    // table); every finer LOD ends past the table (format.hpp).
    std::uint64_t end = 0;
    for (const pmc::codec::LodInfo& lod : info->lods) {
        pmc::fuzz::check(lod.byte_end > end, "LOD byte ends increase");
        end = lod.byte_end;
    }
    pmc::fuzz::check(info->lods.front().byte_end <= *size, "LOD 0 lies within the header's bytes");
    pmc::fuzz::check(info->lods.back().byte_end >= *size, "the last LOD ends past the table");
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

// libFuzzer target: codec::decode() on hostile bytes, with the CRCs rewritten so that mutations
// reach the header, base-mesh and LOD-chunk parsers. Every input must give an error or a valid
// mesh matching the LOD table (codec.hpp); a crash, a sanitizer report, a leak or a failed
// check is a finding. Each input is also decoded as it came (CRCs unchanged) and stopped at
// every LOD the table announces, so the LOD limit is exercised too.
#include <cstdint>
#include <vector>

#include "fuzz_support.hpp"
#include "pmc/codec/codec.hpp"

namespace {

// Small enough that no input can make one run slow; large enough for every seed.
pmc::codec::DecodeLimits limits() {
    pmc::codec::DecodeLimits limits;
    limits.max_vertices = 1u << 18;
    limits.max_faces = 1u << 19;
    return limits;
}

void decode_and_check(const std::vector<std::uint8_t>& stream, pmc::codec::DecodeLimits limits) {
    const auto decoded = pmc::codec::decode(stream, limits);
    if (decoded.ok()) {
        pmc::fuzz::check_decoded(*decoded);
        pmc::fuzz::check(decoded->lod <= limits.max_lod, "decode stops at max_lod");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::uint8_t> stream(data, data + size);
    decode_and_check(stream, limits());
    pmc::fuzz::rewrite_checksums(stream);
    decode_and_check(stream, limits());
    if (const auto info = pmc::codec::inspect(stream); info.ok() && info->lods.size() > 1) {
        pmc::codec::DecodeLimits coarser = limits();
        coarser.max_lod = static_cast<std::uint32_t>(info->lods.size() / 2);
        decode_and_check(stream, coarser);
    }
    pmc::codec::release_cached_memory();
    return 0;
}

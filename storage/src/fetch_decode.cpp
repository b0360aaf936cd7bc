// decode_prefix apart from fetch.cpp: the only part of the fetch that needs the decoder.
#include <string>

#include "pmc/storage/fetch.hpp"

namespace pmc::storage {

Result<codec::Decoded> decode_prefix(const FetchedPrefix& fetched, FetchAttributes attributes) {
    codec::DecodeLimits limits;
    limits.max_lod = fetched.lod;
    limits.attributes = attributes == FetchAttributes::yes;
    auto decoded = codec::decode(fetched.prefix, limits);
    if (!decoded.ok()) {
        return decoded.error().with_context(fetched.entry.name + " LOD " +
                                            std::to_string(fetched.lod));
    }
    const LodRow& expected = fetched.entry.lods[fetched.lod];
    if (decoded->lod != fetched.lod || decoded->mesh.vertex_count() != expected.vertices ||
        decoded->mesh.face_count() != expected.faces) {
        return make_error(ErrorCode::corrupt_stream,
                          fetched.entry.name + ": the catalog says LOD " +
                              std::to_string(fetched.lod) + " has " +
                              std::to_string(expected.vertices) + " vertices and " +
                              std::to_string(expected.faces) +
                              " faces, the stream decoded to LOD " + std::to_string(decoded->lod) +
                              " with " + std::to_string(decoded->mesh.vertex_count()) + " and " +
                              std::to_string(decoded->mesh.face_count()));
    }
    return decoded;
}

}  // namespace pmc::storage

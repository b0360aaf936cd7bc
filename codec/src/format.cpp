#include "format.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "byte_io.hpp"
#include "checksum.hpp"

namespace pmc::codec {
namespace {

Error truncated(const char* what) {
    return make_error(ErrorCode::truncated_stream,
                      std::string("stream ends inside the header (") + what + ")");
}
Error corrupt(const std::string& what) {
    return make_error(ErrorCode::corrupt_stream, "corrupt header: " + what);
}

}  // namespace

std::vector<std::uint8_t> write_header(const Header& header) {
    ByteWriter w;
    for (std::uint8_t b : k_magic)
        w.u8(b);
    w.u16(k_format_version);
    w.u16(header.flags);
    w.u8(static_cast<std::uint8_t>(header.bits));
    for (double m : header.min)
        w.f64(m);
    w.f64(header.step);
    w.varint(header.vertices);
    w.varint(header.faces);
    w.varint(header.chunks.size());
    w.varint(header.first_convex_lod);
    for (const ChunkEntry& c : header.chunks) {
        w.varint(c.bytes);
        w.varint(c.vertices);
        w.varint(c.faces);
        w.u8(c.flags);
        w.u32(c.crc);
    }
    w.u32(crc32(w.data()));
    return std::move(w.data());
}

Result<Header> read_header(std::span<const std::uint8_t> prefix) {
    ByteReader r(prefix);
    std::uint8_t magic[4];
    for (std::uint8_t& b : magic) {
        if (!r.u8(b))
            return truncated("magic");
    }
    if (std::memcmp(magic, k_magic, 4) != 0) {
        return make_error(ErrorCode::corrupt_stream, "not a pmc stream (bad magic bytes)");
    }
    Header h;
    std::uint16_t version;
    if (!r.u16(version))
        return truncated("version");
    if (version != k_format_version) {
        return make_error(ErrorCode::unsupported_version,
                          "stream format version " + std::to_string(version) +
                              " is not supported (this build reads version " +
                              std::to_string(k_format_version) + ")");
    }
    std::uint8_t bits;
    if (!r.u16(h.flags) || !r.u8(bits))
        return truncated("options");
    if ((h.flags & ~k_known_flags) != 0)
        return corrupt("unknown option flags");
    if (bits < k_min_bits || bits > k_max_bits)
        return corrupt("quantization bits out of range");
    h.bits = bits;
    for (double& m : h.min) {
        if (!r.f64(m))
            return truncated("bounding box");
        if (!std::isfinite(m))
            return corrupt("non-finite bounding box");
    }
    if (!r.f64(h.step))
        return truncated("grid step");
    if (!std::isfinite(h.step) || !(h.step > 0))
        return corrupt("grid step is not positive");
    std::uint64_t lod_count;
    if (!r.varint(h.vertices) || !r.varint(h.faces) || !r.varint(lod_count) ||
        !r.varint(h.first_convex_lod)) {
        return truncated("counts");
    }
    // Each LOD entry takes at least 8 bytes: a larger count cannot be real, and checking it
    // before allocating keeps a crafted count from reserving memory.
    if (lod_count == 0)
        return corrupt("no LODs");
    if (lod_count > r.remaining() / 8 + 1) {
        if (prefix.size() < (1u << 20))
            return truncated("LOD table");
        return corrupt("LOD count exceeds the stream");
    }
    if (h.first_convex_lod >= lod_count)
        return corrupt("first convex LOD out of range");
    h.chunks.resize(lod_count);
    for (ChunkEntry& c : h.chunks) {
        if (!r.varint(c.bytes) || !r.varint(c.vertices) || !r.varint(c.faces) || !r.u8(c.flags) ||
            !r.u32(c.crc)) {
            return truncated("LOD table");
        }
        if (c.bytes == 0 || c.bytes > (1ull << 48))
            return corrupt("LOD chunk size out of range");
        if ((c.flags & ~(k_lod_convex | k_lod_refinement)) != 0)
            return corrupt("bad LOD flags");
    }
    if (h.chunks.back().vertices != h.vertices || h.chunks.back().faces != h.faces) {
        return corrupt("last LOD does not match the mesh counts");
    }
    for (std::size_t k = 1; k < h.chunks.size(); ++k) {
        if (h.chunks[k].vertices < h.chunks[k - 1].vertices) {
            return corrupt("LOD " + std::to_string(k) + " has fewer vertices than LOD " +
                           std::to_string(k - 1));
        }
    }
    const std::size_t crc_end = r.position();
    std::uint32_t crc;
    if (!r.u32(crc))
        return truncated("header checksum");
    if (crc != crc32(prefix.first(crc_end)))
        return corrupt("header checksum mismatch");
    h.size = r.position();
    return h;
}

StreamInfo stream_info(const Header& header) {
    StreamInfo info;
    info.format_version = k_format_version;
    info.options.bits = header.bits;
    info.options.connectivity_prediction = (header.flags & k_flag_connectivity_prediction) != 0;
    info.options.curvature_prediction = (header.flags & k_flag_curvature_prediction) != 0;
    info.options.lifting = (header.flags & k_flag_lifting) != 0;
    info.options.adaptive_quantization = (header.flags & k_flag_adaptive_quantization) != 0;
    info.bbox_min = {header.min[0], header.min[1], header.min[2]};
    info.step = header.step;
    info.vertices = header.vertices;
    info.faces = header.faces;
    info.first_convex_lod = static_cast<std::uint32_t>(header.first_convex_lod);
    std::uint64_t end = header.size;
    for (const ChunkEntry& c : header.chunks) {
        end += c.bytes;
        info.lods.push_back({end, c.vertices, c.faces, (c.flags & k_lod_convex) != 0,
                             (c.flags & k_lod_refinement) != 0});
    }
    return info;
}

Result<StreamInfo> inspect(std::span<const std::uint8_t> prefix) {
    PMC_TRY_ASSIGN(Header h, read_header(prefix));
    return stream_info(h);
}

bool is_current_format(std::span<const std::uint8_t> prefix) {
    static_assert(k_format_tag_bytes == sizeof(k_magic) + sizeof(k_format_version));
    if (prefix.size() < k_format_tag_bytes || std::memcmp(prefix.data(), k_magic, 4) != 0)
        return false;
    const auto version = static_cast<std::uint16_t>(prefix[4] | (prefix[5] << 8));
    return version == k_format_version;
}

Result<std::uint64_t> header_size(std::span<const std::uint8_t> prefix) {
    PMC_TRY_ASSIGN(Header h, read_header(prefix));
    return h.size;
}

}  // namespace pmc::codec

#include "format.hpp"

#include <cassert>
#include <cmath>
#include <cstring>
#include <string>

#include "byte_io.hpp"
#include "checksum.hpp"

namespace pmc::codec {
namespace {

constexpr std::uint16_t k_distance_infinite = 0xffff;
constexpr int k_distance_exponents = 63;  // e in 0..62
constexpr int k_distance_bias = 60;

// Each table entry takes at least 8 bytes (three varints, flags and a CRC).
constexpr std::uint64_t k_min_entry_bytes = 8;
constexpr std::uint64_t k_max_chunk_bytes = 1ull << 48;

Error truncated(const char* what) {
    return make_error(ErrorCode::truncated_stream,
                      std::string("stream ends inside the header (") + what + ")");
}
Error corrupt(const std::string& what) {
    return make_error(ErrorCode::corrupt_stream, "corrupt header: " + what);
}
Error corrupt_table(const std::string& what) {
    return make_error(ErrorCode::corrupt_stream, "corrupt LOD table: " + what);
}

void write_entry(ByteWriter& w, const ChunkEntry& c) {
    w.varint(c.bytes);
    w.varint(c.vertices);
    w.varint(c.faces);
    w.u8(c.flags);
    w.u32(c.crc);
}

// False when the reader runs out.
bool read_entry(ByteReader& r, ChunkEntry& c) {
    return r.varint(c.bytes) && r.varint(c.vertices) && r.varint(c.faces) && r.u8(c.flags) &&
           r.u32(c.crc);
}

Status check_entry(const ChunkEntry& c, std::size_t k) {
    if (c.bytes == 0 || c.bytes > k_max_chunk_bytes)
        return corrupt_table("LOD " + std::to_string(k) + " chunk size out of range");
    if ((c.flags & ~(k_lod_convex | k_lod_refinement | k_lod_restore)) != 0 ||
        ((c.flags & k_lod_restore) != 0 && (c.flags & k_lod_refinement) != 0))
        return corrupt_table("bad flags for LOD " + std::to_string(k));
    return {};
}

Status read_sections(ByteReader& r, Header& h) {
    std::uint64_t previous = 0;
    bool has_attribute_bytes = false;
    for (;;) {
        std::uint64_t tag;
        if (!r.varint(tag))
            return corrupt_table("sections run past the table");
        if (tag == 0) {
            if ((h.flags & k_flag_attributes) != 0 && h.lod_count > 1 && !has_attribute_bytes)
                return corrupt_table("attributes without their bytes section");
            return {};
        }
        if (tag <= previous)
            return corrupt_table("sections out of order");
        previous = tag;
        std::uint64_t length;
        if (!r.varint(length) || length > r.remaining())
            return corrupt_table("a section runs past the table");
        if (tag == k_section_distortion) {
            if (length != 4 * h.lod_count)
                return corrupt_table("distortion section of the wrong size");
            for (ChunkEntry& c : h.chunks) {
                std::uint16_t rms = 0, hausdorff = 0;
                (void)(r.u16(rms) && r.u16(hausdorff));  // length checked above
                c.distortion = SurfaceDistance{decode_distance(rms), decode_distance(hausdorff)};
            }
            continue;
        }
        if (tag == k_section_attribute_bytes && (h.flags & k_flag_attributes) != 0) {
            const std::size_t end = r.position() + static_cast<std::size_t>(length);
            for (std::size_t k = 1; k < h.chunks.size(); ++k) {
                ChunkEntry& c = h.chunks[k];
                if (!r.varint(c.attribute_bytes) || r.position() > end ||
                    c.attribute_bytes > c.bytes ||
                    ((c.flags & k_lod_refinement) != 0 && c.attribute_bytes != 0))
                    return corrupt_table("bad attribute bytes for LOD " + std::to_string(k));
            }
            if (r.position() != end)
                return corrupt_table("attribute bytes section of the wrong size");
            has_attribute_bytes = true;
            continue;
        }
        if ((tag & 1) != 0) {
            return make_error(ErrorCode::unsupported_version,
                              "the stream needs section " + std::to_string(tag) +
                                  ", which this build does not know");
        }
        (void)r.skip(static_cast<std::size_t>(length));  // length checked above
    }
}

Status check_counts(const Header& h) {
    if (h.first_convex_lod >= h.lod_count)
        return corrupt_table("first convex LOD out of range");
    const ChunkEntry& last = h.chunks.back();
    if (last.vertices != h.vertices || last.faces != h.faces)
        return corrupt_table("last LOD does not match the mesh counts");
    if ((h.flags & k_flag_exact_positions) != 0 && (last.flags & k_lod_restore) == 0)
        return corrupt_table("exact positions without a restore LOD");
    for (std::size_t k = 1; k < h.chunks.size(); ++k) {
        const bool restore = (h.chunks[k].flags & k_lod_restore) != 0;
        if (restore && k + 1 != h.chunks.size())
            return corrupt_table("a restore LOD before the last");
        if (restore ? h.chunks[k].vertices > h.chunks[k - 1].vertices
                    : h.chunks[k].vertices < h.chunks[k - 1].vertices) {
            return corrupt_table("LOD " + std::to_string(k) + " has " +
                                 (restore ? "more" : "fewer") + " vertices than LOD " +
                                 std::to_string(k - 1));
        }
    }
    return {};
}

Status read_table(std::span<const std::uint8_t> table, Header& h) {
    ByteReader r(table.first(table.size() - 4));
    if (!r.varint(h.first_convex_lod))
        return corrupt_table("truncated");
    h.chunks.resize(h.lod_count);
    for (std::size_t k = 1; k < h.chunks.size(); ++k) {
        if (!read_entry(r, h.chunks[k]))
            return corrupt_table("truncated");
        PMC_TRY(check_entry(h.chunks[k], k));
    }
    PMC_TRY(read_sections(r, h));
    if (r.remaining() != 0)
        return corrupt_table("bytes after the last section");
    ByteReader tail(table.last(4));
    std::uint32_t crc = 0;
    (void)tail.u32(crc);
    if (crc != crc32(table.first(table.size() - 4)))
        return corrupt_table("checksum mismatch");
    h.has_table = true;
    std::uint64_t refinements = 0;
    for (const ChunkEntry& c : h.chunks)
        refinements += (c.flags & k_lod_refinement) ? 1 : 0;
    if (refinements != h.refinements)
        return corrupt_table("refinement LODs disagree with the header");
    return check_counts(h);
}

// The header's attribute fields (flags bit 5): the base mesh's attribute bytes and where the
// description lies in the prefix (parsed once the header's checksum holds).
Status read_attribute_fields(ByteReader& r, std::span<const std::uint8_t> prefix, ChunkEntry& base,
                             std::span<const std::uint8_t>& description) {
    std::uint64_t description_bytes = 0;
    if (!r.varint(base.attribute_bytes) || !r.varint(description_bytes))
        return truncated("attributes");
    if (base.attribute_bytes > base.bytes)
        return corrupt("the base mesh's attributes exceed its chunk");
    if (description_bytes > r.remaining())
        return truncated("attribute description");
    description = prefix.subspan(r.position(), static_cast<std::size_t>(description_bytes));
    (void)r.skip(static_cast<std::size_t>(description_bytes));
    return {};
}

}  // namespace

std::uint16_t encode_distance(double distance) {
    if (!(distance > 0))
        return 0;
    if (std::isinf(distance) || std::isnan(distance))
        return k_distance_infinite;
    // distance = f * 2^x with f in [0.5, 1): the mantissa (1024 + m) / 1024 = 2 f.
    int x = 0;
    const double f = std::frexp(distance, &x);
    int e = x - 1 - 10 + k_distance_bias;  // (1024 + m) * 2^(e - 60) with 1024 + m ~ 2048 f
    double m = std::ceil(2048 * f) - 1024;
    if (m >= 1024) {
        m = 0;
        ++e;
    }
    if (e < 0)
        return 1;  // below the smallest code: round up to it
    if (e >= k_distance_exponents)
        return k_distance_infinite;
    return static_cast<std::uint16_t>(1 + e * 1024 + static_cast<int>(m));
}

double decode_distance(std::uint16_t code) {
    if (code == 0)
        return 0.0;
    if (code == k_distance_infinite || code > 1 + (k_distance_exponents - 1) * 1024 + 1023)
        return INFINITY;
    const int e = (code - 1) / 1024, m = (code - 1) % 1024;
    return std::ldexp(1024.0 + m, e - k_distance_bias);
}

std::uint64_t Header::stream_bytes() const {
    assert(has_table);
    std::uint64_t end = table_offset() + table_bytes;
    for (std::size_t k = 1; k < chunks.size(); ++k)
        end += chunks[k].bytes;
    return end;
}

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
    w.varint(header.refinements);
    write_entry(w, header.chunks[0]);
    w.varint(header.table_bytes);
    if ((header.flags & k_flag_attributes) != 0) {
        w.varint(header.chunks[0].attribute_bytes);
        ByteWriter description;
        write_attribute_description(header.attributes, header.metadata, description);
        w.varint(description.data().size());
        w.bytes(description.data());
    }
    w.u32(crc32(w.data()));
    return std::move(w.data());
}

std::vector<std::uint8_t> write_table(const Header& header) {
    ByteWriter w;
    w.varint(header.first_convex_lod);
    for (std::size_t k = 1; k < header.chunks.size(); ++k)
        write_entry(w, header.chunks[k]);
    if (header.chunks[0].distortion) {
        w.varint(k_section_distortion);
        w.varint(4 * header.chunks.size());
        for (const ChunkEntry& c : header.chunks) {
            assert(c.distortion);
            w.u16(encode_distance(c.distortion->rms));
            w.u16(encode_distance(c.distortion->hausdorff));
        }
    }
    if ((header.flags & k_flag_attributes) != 0 && header.chunks.size() > 1) {
        ByteWriter counts;
        for (std::size_t k = 1; k < header.chunks.size(); ++k)
            counts.varint(header.chunks[k].attribute_bytes);
        w.varint(k_section_attribute_bytes);
        w.varint(counts.data().size());
        w.bytes(counts.data());
    }
    w.varint(0);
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
    ChunkEntry base;
    if (!r.varint(h.vertices) || !r.varint(h.faces) || !r.varint(h.lod_count) ||
        !r.varint(h.refinements) || !read_entry(r, base) || !r.varint(h.table_bytes)) {
        return truncated("counts");
    }
    if (h.lod_count == 0)
        return corrupt("no LODs");
    if (h.refinements >= static_cast<std::uint64_t>(h.bits) || h.refinements >= h.lod_count)
        return corrupt("impossible refinement LODs");
    if ((h.flags & k_flag_exact_positions) != 0 && h.lod_count < 2)
        return corrupt("exact positions without a restore LOD");
    if ((base.flags & (k_lod_refinement | k_lod_restore)) != 0)
        return corrupt("the base mesh cannot be a refinement or restore LOD");
    PMC_TRY(check_entry(base, 0));
    // The table's size bounds the LOD count before anything is allocated for it.
    if (h.table_bytes < 6 || h.table_bytes > k_max_chunk_bytes)
        return corrupt("LOD table size out of range");
    if (h.lod_count - 1 > h.table_bytes / k_min_entry_bytes)
        return corrupt("LOD count exceeds the table");
    std::span<const std::uint8_t> description;
    if ((h.flags & k_flag_attributes) != 0)
        PMC_TRY(read_attribute_fields(r, prefix, base, description));
    const std::size_t crc_end = r.position();
    std::uint32_t crc;
    if (!r.u32(crc))
        return truncated("header checksum");
    if (crc != crc32(prefix.first(crc_end)))
        return corrupt("header checksum mismatch");
    if ((h.flags & k_flag_attributes) != 0) {
        ByteReader d(description);
        PMC_TRY(read_attribute_description(d, h.attributes, h.metadata));
        if (d.remaining() != 0)
            return corrupt("bytes after the attribute description");
    }
    h.size = r.position();
    h.chunks.push_back(base);
    if (h.lod_count == 1 && (base.vertices != h.vertices || base.faces != h.faces))
        return corrupt("the only LOD does not match the mesh counts");
    const std::uint64_t table_end = h.table_offset() + h.table_bytes;
    if (prefix.size() >= table_end)
        PMC_TRY(read_table(prefix.subspan(h.table_offset(), h.table_bytes), h));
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
    info.options.exact_positions = (header.flags & k_flag_exact_positions) != 0;
    for (const AttributePlan& p : header.attributes) {
        if (p.info.coding == AttributeCoding::exact)
            info.options.exact_attributes = true;
        else if (p.info.coding == AttributeCoding::octahedral)
            info.options.normal_bits = p.info.bits;
        else if (p.info.coding == AttributeCoding::quantized)
            info.options.attribute_bits = p.info.bits;
    }
    info.options.measure_distortion = header.chunks[0].distortion.has_value();
    info.bbox_min = {header.min[0], header.min[1], header.min[2]};
    info.step = header.step;
    info.vertices = header.vertices;
    info.faces = header.faces;
    info.first_convex_lod = static_cast<std::uint32_t>(header.first_convex_lod);
    std::uint64_t end = header.table_offset() + header.table_bytes;
    for (std::size_t k = 0; k < (header.has_table ? header.chunks.size() : 1); ++k) {
        const ChunkEntry& c = header.chunks[k];
        if (k > 0)
            end += c.bytes;
        LodInfo lod;
        // The last LOD ends with the stream, so a mesh of one LOD counts its table too.
        lod.byte_end = k == 0 && header.lod_count > 1 ? header.table_offset() : end;
        lod.vertices = c.vertices;
        lod.faces = c.faces;
        lod.all_convex = (c.flags & k_lod_convex) != 0;
        lod.refinement = (c.flags & k_lod_refinement) != 0;
        lod.restores_input = (c.flags & k_lod_restore) != 0;
        lod.distortion = c.distortion;
        lod.attribute_bytes = c.attribute_bytes;
        info.lods.push_back(lod);
    }
    for (const AttributePlan& p : header.attributes)
        info.attributes.push_back(p.info);
    info.metadata_lines = header.metadata.size();
    return info;
}

Result<StreamInfo> inspect(std::span<const std::uint8_t> prefix) {
    PMC_TRY_ASSIGN(Header h, read_header(prefix));
    if (!h.has_table) {
        return make_error(ErrorCode::truncated_stream,
                          "the stream ends before its LOD table (" + std::to_string(prefix.size()) +
                              " bytes, the table ends at " +
                              std::to_string(h.table_offset() + h.table_bytes) + ")");
    }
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
    return h.table_offset() + h.table_bytes;
}

}  // namespace pmc::codec

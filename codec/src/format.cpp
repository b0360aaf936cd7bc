#include "format.hpp"

#include <cassert>
#include <cmath>
#include <cstring>
#include <functional>
#include <string>

#include "byte_io.hpp"
#include "checksum.hpp"

namespace pmc::codec {
namespace {

constexpr std::uint16_t k_distance_infinite = 0xffff;
constexpr int k_distance_exponents = 63;  // e in 0..62
constexpr int k_distance_bias = 60;

constexpr std::uint64_t k_max_chunk_bytes = 1ull << 48;
constexpr std::uint8_t k_known_lod_flags = k_lod_convex | k_lod_refinement | k_lod_restore;
constexpr std::uint8_t k_known_lod_flags_v11 = k_known_lod_flags | k_lod_unlifted | k_lod_sections;

Error truncated(const char* what) {
    return make_error(ErrorCode::truncated_stream,
                      std::string("stream ends inside the header (") + what + ")");
}
Error corrupt(const std::string& what) {
    return make_error(ErrorCode::corrupt_stream, "corrupt header: " + what);
}
Error corrupt_entry(std::size_t k, const std::string& what) {
    return make_error(ErrorCode::corrupt_stream,
                      "corrupt LOD " + std::to_string(k) + " entry: " + what);
}

std::uint64_t zigzag(std::int64_t v) {
    return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
}
std::int64_t unzigzag(std::uint64_t v) {
    return static_cast<std::int64_t>(v >> 1) ^ -static_cast<std::int64_t>(v & 1);
}

// `base` changed by a zigzag-coded amount, false when the result leaves 0..2^62.
bool apply_change(std::uint64_t base, std::uint64_t change, std::uint64_t& out) {
    const std::int64_t d = unzigzag(change);
    constexpr std::uint64_t k_max_count = 1ull << 62;
    if (d < 0 ? static_cast<std::uint64_t>(-(d + 1)) + 1 > base
              : static_cast<std::uint64_t>(d) > k_max_count - base)
        return false;
    out = d < 0 ? base - (static_cast<std::uint64_t>(-(d + 1)) + 1)
                : base + static_cast<std::uint64_t>(d);
    return true;
}

// Sections the reader does not know (version 8 defines none): skipped when optional, refused
// when required. Sets ran_out when the reader runs out before the terminating 0.
Status skip_sections(ByteReader& r, bool& ran_out, const std::function<Error(std::string)>& bad) {
    std::uint64_t previous = 0;
    for (;;) {
        std::uint64_t tag = 0;
        if (!r.varint(tag)) {
            ran_out = true;
            return {};
        }
        if (tag == 0)
            return {};
        if (tag <= previous)
            return bad("sections out of order");
        previous = tag;
        std::uint64_t length = 0;
        if (!r.varint(length) || length > r.remaining()) {
            ran_out = true;
            return {};
        }
        if ((tag & 1) != 0) {
            return make_error(ErrorCode::unsupported_version,
                              "the stream needs section " + std::to_string(tag) +
                                  ", which this build does not know");
        }
        (void)r.skip(static_cast<std::size_t>(length));  // length checked above
    }
}

// The checks that need the whole list: what the header says of the LODs.
Status check_complete(const Header& h) {
    const ChunkEntry& last = h.chunks.back();
    if (last.vertices != h.vertices || last.faces != h.faces)
        return corrupt_entry(h.chunks.size() - 1, "the last LOD does not match the mesh counts");
    if ((h.flags & k_flag_exact_positions) != 0 && (last.flags & k_lod_restore) == 0)
        return corrupt_entry(h.chunks.size() - 1, "exact positions without a restore LOD");
    std::uint64_t refinements = 0;
    for (const ChunkEntry& c : h.chunks)
        refinements += (c.flags & k_lod_refinement) ? 1 : 0;
    if (refinements != h.refinements)
        return corrupt("refinement LODs disagree with the LODs' entries");
    return {};
}

// Where the header's attribute description lies in the prefix (parsed once the header's
// checksum holds).
Status find_description(ByteReader& r, std::span<const std::uint8_t> prefix,
                        std::span<const std::uint8_t>& description) {
    std::uint64_t description_bytes = 0;
    if (!r.varint(description_bytes))
        return truncated("attributes");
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
    w.varint(header.lod_count);
    w.varint(header.refinements);
    w.varint(header.first_convex_lod);
    if ((header.flags & k_flag_attributes) != 0) {
        ByteWriter description;
        write_attribute_description(header.attributes, header.metadata, description);
        w.varint(description.data().size());
        w.bytes(description.data());
    }
    w.varint(0);  // no section
    w.u32(crc32(w.data()));
    return std::move(w.data());
}

std::vector<std::uint8_t> write_entry(std::uint16_t flags, const ChunkEntry& entry,
                                      const ChunkEntry* previous) {
    ByteWriter w;
    const std::uint64_t vertices = previous ? previous->vertices : 0;
    const std::uint64_t faces = previous ? previous->faces : 0;
    w.varint(entry.bytes);
    w.varint(zigzag(static_cast<std::int64_t>(entry.vertices - vertices)));
    w.varint(zigzag(static_cast<std::int64_t>(entry.faces - faces)));
    w.u8(entry.flags);
    if ((flags & k_flag_distortion) != 0) {
        assert(entry.distortion);
        w.u16(encode_distance(entry.distortion->rms));
        w.u16(encode_distance(entry.distortion->hausdorff));
    }
    if ((flags & k_flag_attributes) != 0)
        w.varint(entry.attribute_bytes);
    assert((entry.flags & k_lod_sections) == 0);  // no section, hence no terminator
    return std::move(w.data());
}

std::size_t append_record(std::vector<std::uint8_t>& stream, std::uint16_t flags, ChunkEntry& entry,
                          const ChunkEntry* previous, std::span<const std::uint8_t> chunk) {
    entry.bytes = chunk.size();
    const std::vector<std::uint8_t> bytes = write_entry(flags, entry, previous);
    const std::size_t start = stream.size();
    stream.insert(stream.end(), bytes.begin(), bytes.end());
    entry.chunk_offset = stream.size();
    stream.insert(stream.end(), chunk.begin(), chunk.end());
    const std::uint32_t crc = crc32(std::span<const std::uint8_t>(stream).subspan(start));
    for (int i = 0; i < 4; ++i)
        stream.push_back(static_cast<std::uint8_t>(crc >> (8 * i)));
    entry.end = stream.size();
    return bytes.size() + 4;
}

Status read_entry(std::uint16_t version, std::uint16_t flags, std::span<const std::uint8_t> bytes,
                  const ChunkEntry* previous, std::size_t k, ChunkEntry& entry,
                  std::size_t& entry_size) {
    ByteReader r(bytes);
    const Error ran_out = make_error(ErrorCode::truncated_stream,
                                     "stream ends inside LOD " + std::to_string(k) + "'s entry");
    std::uint64_t vertex_change = 0, face_change = 0;
    entry = ChunkEntry{};
    if (!r.varint(entry.bytes) || !r.varint(vertex_change) || !r.varint(face_change) ||
        !r.u8(entry.flags))
        return ran_out;
    if (entry.bytes == 0 || entry.bytes > k_max_chunk_bytes)
        return corrupt_entry(k, "chunk size out of range");
    const bool v11 = version >= k_unlifted_steps_version;
    if ((entry.flags & ~(v11 ? k_known_lod_flags_v11 : k_known_lod_flags)) != 0 ||
        ((entry.flags & k_lod_restore) != 0 && (entry.flags & k_lod_refinement) != 0))
        return corrupt_entry(k, "bad flags");
    if ((entry.flags & k_lod_unlifted) != 0 &&
        (previous == nullptr || (flags & k_flag_lifting) == 0 ||
         (entry.flags & (k_lod_refinement | k_lod_restore)) != 0))
        return corrupt_entry(k, "an unlifted LOD that is not a lifted stream's decimation LOD");
    if (previous == nullptr && (entry.flags & (k_lod_refinement | k_lod_restore)) != 0)
        return corrupt_entry(k, "the base mesh cannot be a refinement or restore LOD");
    if (previous != nullptr && (previous->flags & k_lod_restore) != 0)
        return corrupt_entry(k, "a LOD after the restore LOD");
    if (!apply_change(previous ? previous->vertices : 0, vertex_change, entry.vertices) ||
        !apply_change(previous ? previous->faces : 0, face_change, entry.faces))
        return corrupt_entry(k, "counts out of range");
    if (previous != nullptr) {
        const bool restore = (entry.flags & k_lod_restore) != 0;
        if (restore ? entry.vertices > previous->vertices : entry.vertices < previous->vertices) {
            return corrupt_entry(k, std::string(restore ? "more" : "fewer") +
                                        " vertices than LOD " + std::to_string(k - 1));
        }
    }
    if ((flags & k_flag_distortion) != 0) {
        std::uint16_t rms = 0, hausdorff = 0;
        if (!r.u16(rms) || !r.u16(hausdorff))
            return ran_out;
        entry.distortion = SurfaceDistance{decode_distance(rms), decode_distance(hausdorff)};
    }
    if ((flags & k_flag_attributes) != 0) {
        if (!r.varint(entry.attribute_bytes))
            return ran_out;
        if (entry.attribute_bytes > entry.bytes ||
            ((entry.flags & k_lod_refinement) != 0 && entry.attribute_bytes != 0))
            return corrupt_entry(k, "attribute bytes out of range");
    }
    if (!v11 || (entry.flags & k_lod_sections) != 0) {
        bool ran_out_in_sections = false;
        PMC_TRY(skip_sections(r, ran_out_in_sections,
                              [k](std::string what) { return corrupt_entry(k, what); }));
        if (ran_out_in_sections)
            return ran_out;
    }
    entry_size = r.position();
    return {};
}

Result<Header> read_header_alone(std::span<const std::uint8_t> prefix) {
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
    if (!is_decodable_version(version)) {
        return make_error(ErrorCode::unsupported_version,
                          "stream format version " + std::to_string(version) +
                              " is not supported (this build reads versions " +
                              std::to_string(k_first_stable_version) + " to " +
                              std::to_string(k_format_version) + ")");
    }
    h.version = version;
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
    if (!r.varint(h.vertices) || !r.varint(h.faces) || !r.varint(h.lod_count) ||
        !r.varint(h.refinements) || !r.varint(h.first_convex_lod)) {
        return truncated("counts");
    }
    if (h.lod_count == 0)
        return corrupt("no LODs");
    if (h.refinements >= static_cast<std::uint64_t>(h.bits) || h.refinements >= h.lod_count)
        return corrupt("impossible refinement LODs");
    if ((h.flags & k_flag_exact_positions) != 0 && h.lod_count < 2)
        return corrupt("exact positions without a restore LOD");
    if (h.first_convex_lod >= h.lod_count)
        return corrupt("first convex LOD out of range");
    std::span<const std::uint8_t> description;
    if ((h.flags & k_flag_attributes) != 0)
        PMC_TRY(find_description(r, prefix, description));
    bool ran_out = false;
    PMC_TRY(skip_sections(r, ran_out, [](std::string what) { return corrupt(what); }));
    if (ran_out)
        return truncated("sections");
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
    return h;
}

Result<Header> read_header(std::span<const std::uint8_t> prefix) {
    PMC_TRY_ASSIGN(Header h, read_header_alone(prefix));
    // The records, as far as the prefix holds them; the list grows per record read, never by
    // the header's count.
    std::uint64_t offset = h.size, refinements = 0;
    while (h.chunks.size() < h.lod_count && offset < prefix.size()) {
        const std::size_t k = h.chunks.size();
        ChunkEntry e;
        std::size_t entry_size = 0;
        const Status s =
            read_entry(h.version, h.flags, prefix.subspan(static_cast<std::size_t>(offset)),
                       k == 0 ? nullptr : &h.chunks.back(), k, e, entry_size);
        if (!s.ok()) {
            if (s.error().code == ErrorCode::truncated_stream)
                break;
            return s.error();
        }
        if ((e.flags & k_lod_restore) != 0 && k + 1 != h.lod_count)
            return corrupt_entry(k, "a restore LOD before the last");
        // The decoder gains a bit of precision per refinement LOD from the header's count on,
        // so a prefix may never hold more of them than the header says.
        refinements += (e.flags & k_lod_refinement) != 0 ? 1 : 0;
        if (refinements > h.refinements)
            return corrupt_entry(k, "more refinement LODs than the header says");
        e.chunk_offset = offset + entry_size;
        if (e.bytes + 4 > prefix.size() - e.chunk_offset) {
            h.cut_lod_end = e.chunk_offset + e.bytes + 4;
            break;  // the prefix ends inside this LOD's chunk
        }
        e.end = e.chunk_offset + e.bytes + 4;
        const std::span<const std::uint8_t> record = prefix.subspan(
            static_cast<std::size_t>(offset), static_cast<std::size_t>(e.end - 4 - offset));
        ByteReader tail(prefix.subspan(static_cast<std::size_t>(e.end - 4), 4));
        std::uint32_t record_crc = 0;
        (void)tail.u32(record_crc);
        if (record_crc != crc32(record))
            return make_error(ErrorCode::corrupt_stream,
                              "corrupt LOD " + std::to_string(k) + ": checksum mismatch");
        h.chunks.push_back(e);
        offset = e.end;
    }
    if (h.complete()) {
        PMC_TRY(check_complete(h));
        if (prefix.size() > offset) {
            return make_error(ErrorCode::corrupt_stream,
                              std::to_string(prefix.size() - offset) +
                                  " bytes after the last LOD (the stream ends at " +
                                  std::to_string(offset) + ")");
        }
    }
    return h;
}

Error base_mesh_cut(const Header& header, std::uint64_t prefix_bytes) {
    std::string message = "the stream ends before its base mesh is complete (" +
                          std::to_string(prefix_bytes) + " bytes";
    if (header.cut_lod_end != 0)
        message += ", the base mesh ends at " + std::to_string(header.cut_lod_end);
    return make_error(ErrorCode::truncated_stream, message + ")");
}

LodInfo lod_info(const ChunkEntry& c) {
    LodInfo lod;
    lod.byte_end = c.end;
    lod.vertices = c.vertices;
    lod.faces = c.faces;
    lod.all_convex = (c.flags & k_lod_convex) != 0;
    lod.refinement = (c.flags & k_lod_refinement) != 0;
    lod.restores_input = (c.flags & k_lod_restore) != 0;
    lod.distortion = c.distortion;
    lod.attribute_bytes = c.attribute_bytes;
    return lod;
}

StreamInfo stream_info(const Header& header) {
    StreamInfo info;
    info.format_version = header.version;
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
    info.options.measure_distortion = (header.flags & k_flag_distortion) != 0;
    info.bbox_min = {header.min[0], header.min[1], header.min[2]};
    info.step = header.step;
    info.vertices = header.vertices;
    info.faces = header.faces;
    info.lod_count = header.lod_count;
    info.header_bytes = header.size;
    info.first_convex_lod = static_cast<std::uint32_t>(header.first_convex_lod);
    for (const ChunkEntry& c : header.chunks)
        info.lods.push_back(lod_info(c));
    for (const AttributePlan& p : header.attributes)
        info.attributes.push_back(p.info);
    info.metadata_lines = header.metadata.size();
    return info;
}

Result<StreamInfo> inspect(std::span<const std::uint8_t> prefix) {
    PMC_TRY_ASSIGN(Header h, read_header(prefix));
    if (h.chunks.empty())
        return base_mesh_cut(h, prefix.size());
    return stream_info(h);
}

namespace {

// The version in a stream's first k_format_tag_bytes bytes, if they start a pmc stream.
std::optional<std::uint16_t> tagged_version(std::span<const std::uint8_t> prefix) {
    static_assert(k_format_tag_bytes == sizeof(k_magic) + sizeof(k_format_version));
    if (prefix.size() < k_format_tag_bytes || std::memcmp(prefix.data(), k_magic, 4) != 0)
        return std::nullopt;
    return static_cast<std::uint16_t>(prefix[4] | (prefix[5] << 8));
}

}  // namespace

bool is_decodable_version(std::uint32_t version) {
    return version >= k_first_stable_version && version <= k_format_version;
}

bool is_current_format(std::span<const std::uint8_t> prefix) {
    return tagged_version(prefix) == k_format_version;
}

bool is_decodable_format(std::span<const std::uint8_t> prefix) {
    const std::optional<std::uint16_t> version = tagged_version(prefix);
    return version && is_decodable_version(*version);
}

Result<std::uint64_t> header_size(std::span<const std::uint8_t> prefix) {
    PMC_TRY_ASSIGN(Header h, read_header_alone(prefix));
    return h.size;
}

// --- LodTableReader ----------------------------------------------------------------------

Result<LodTableReader> LodTableReader::start(std::span<const std::uint8_t> prefix) {
    PMC_TRY_ASSIGN(const Header h, read_header_alone(prefix));
    LodTableReader reader;
    reader.m_flags = h.flags;
    reader.m_version = h.version;
    reader.m_header_refinements = h.refinements;
    reader.m_info = stream_info(h);
    reader.m_next = h.size;
    return reader;
}

Status LodTableReader::read_next(std::span<const std::uint8_t> bytes) {
    assert(!done());
    const std::size_t k = m_info.lods.size();
    ChunkEntry previous;
    if (k > 0) {
        const LodInfo& p = m_info.lods.back();
        previous.vertices = p.vertices;
        previous.faces = p.faces;
        previous.flags = static_cast<std::uint8_t>((p.all_convex ? k_lod_convex : 0) |
                                                   (p.refinement ? k_lod_refinement : 0) |
                                                   (p.restores_input ? k_lod_restore : 0));
    }
    ChunkEntry e;
    std::size_t entry_size = 0;
    PMC_TRY(read_entry(m_version, m_flags, bytes, k == 0 ? nullptr : &previous, k, e, entry_size));
    if ((e.flags & k_lod_restore) != 0 && k + 1 != m_info.lod_count)
        return corrupt_entry(k, "a restore LOD before the last");
    m_refinements += (e.flags & k_lod_refinement) != 0 ? 1 : 0;
    if (m_refinements > m_header_refinements)
        return corrupt_entry(k, "more refinement LODs than the header says");
    e.end = m_next + entry_size + e.bytes + 4;
    m_info.lods.push_back(lod_info(e));
    m_next = e.end;
    if (done() && (e.vertices != m_info.vertices || e.faces != m_info.faces))
        return corrupt_entry(k, "the last LOD does not match the mesh counts");
    return {};
}

}  // namespace pmc::codec

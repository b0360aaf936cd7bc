// The stream layout of format 8 (format.hpp): each LOD's entry lies beside its chunk, so a
// LOD's prefix holds its own entries and no finer one's; the table reads piece by piece; the
// header's and the entries' sections are skipped or refused by their tag; bytes past the last
// LOD are an error; distances are stored as 16-bit codes rounded up.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "byte_io.hpp"
#include "checksum.hpp"
#include "format.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

std::vector<std::uint8_t> sample_stream(bool distortion = true) {
    EncodeOptions options;
    options.measure_distortion = distortion;
    auto encoded = encode(io::synthetic::bumpy_sphere(2, 4), options);
    EXPECT_TRUE(encoded.ok());
    EXPECT_GE(encoded->info.lods.size(), 3u);
    return encoded->bytes;
}

// The stream with an extra section in its header (`lod` < 0) or in LOD `lod`'s entry (its
// flags then saying it has sections), the checksums made to match.
std::vector<std::uint8_t> with_extra_section(const std::vector<std::uint8_t>& stream, int lod,
                                             std::uint64_t tag, std::vector<std::uint8_t> payload) {
    auto header = read_header(stream);
    EXPECT_TRUE(header.ok());
    Header h = *header;
    ByteWriter section;
    section.varint(tag);
    section.varint(payload.size());
    for (std::uint8_t b : payload)
        section.u8(b);
    section.varint(0);
    std::vector<std::uint8_t> out = write_header(h);
    if (lod < 0) {
        // Drop the end marker and the CRC, add the section, end the header again.
        out.resize(out.size() - 5);
        out.insert(out.end(), section.data().begin(), section.data().end());
        ByteWriter crc;
        crc.u32(crc32(out));
        out.insert(out.end(), crc.data().begin(), crc.data().end());
    }
    for (std::size_t k = 0; k < h.chunks.size(); ++k) {
        const ChunkEntry& c = h.chunks[k];
        const auto chunk = std::span<const std::uint8_t>(stream).subspan(c.chunk_offset, c.bytes);
        if (static_cast<int>(k) != lod) {
            append_record(out, h.flags, h.chunks[k], k == 0 ? nullptr : &h.chunks[k - 1], chunk);
            continue;
        }
        std::vector<std::uint8_t> record =
            write_entry(h.flags, c, k == 0 ? nullptr : &h.chunks[k - 1]);
        // From version 11 an entry has sections when its flags (after three varints) say so.
        std::size_t flags_at = 0;
        for (int varints = 0; varints < 3; ++flags_at)
            varints += (record[flags_at] & 0x80) == 0;
        record[flags_at] |= k_lod_sections;
        record.insert(record.end(), section.data().begin(), section.data().end());
        record.insert(record.end(), chunk.begin(), chunk.end());
        ByteWriter crc;
        crc.u32(crc32(record));
        out.insert(out.end(), record.begin(), record.end());
        out.insert(out.end(), crc.data().begin(), crc.data().end());
    }
    return out;
}

TEST(StreamFormat, DistanceCodesRoundUpWithinATenthOfAPercent) {
    EXPECT_EQ(encode_distance(0.0), 0u);
    EXPECT_EQ(decode_distance(0), 0.0);
    EXPECT_TRUE(std::isinf(decode_distance(encode_distance(INFINITY))));
    std::uint16_t previous = 0;
    for (double x = 1e-14; x < 4e3; x *= 1.0137) {
        const std::uint16_t code = encode_distance(x);
        const double back = decode_distance(code);
        EXPECT_GE(back, x) << x;
        EXPECT_LE(back, x * (1 + 1.0 / 1024) * (1 + 1e-12)) << x;
        EXPECT_GE(code, previous) << x;               // monotonic
        EXPECT_EQ(encode_distance(back), code) << x;  // a decoded value is its own code
        previous = code;
    }
}

TEST(StreamFormat, EachLodsPrefixHoldsItsOwnEntriesAndNoFinerOnes) {
    const std::vector<std::uint8_t> stream = sample_stream();
    const auto info = inspect(stream);
    ASSERT_TRUE(info.ok());
    ASSERT_TRUE(info->complete());
    EXPECT_EQ(info->total_bytes(), stream.size());
    // LOD 0's record follows the header at once.
    EXPECT_EQ(info->header_bytes, *header_size(stream));
    const auto header = read_header(stream);
    ASSERT_TRUE(header.ok());
    for (std::size_t k = 0; k < info->lods.size(); ++k) {
        const std::uint64_t end = info->lods[k].byte_end;
        const std::vector<std::uint8_t> prefix(stream.begin(),
                                               stream.begin() + static_cast<std::ptrdiff_t>(end));
        const auto decoded = decode(prefix);
        ASSERT_TRUE(decoded.ok()) << decoded.error().message;
        EXPECT_EQ(decoded->lod, k);
        EXPECT_EQ(decoded->lod_count, info->lods.size());
        EXPECT_EQ(decoded->mesh.vertex_count(), info->lods[k].vertices);
        // The prefix tells of its own LODs, exactly as the whole stream does.
        const auto partial = inspect(prefix);
        ASSERT_TRUE(partial.ok()) << partial.error().message;
        ASSERT_EQ(partial->lods.size(), k + 1);
        EXPECT_EQ(partial->complete(), k + 1 == info->lods.size());
        EXPECT_EQ(partial->lods.back().byte_end, end);
        EXPECT_EQ(partial->lods.back().vertices, info->lods[k].vertices);
        EXPECT_EQ(partial->lods.back().faces, info->lods[k].faces);
        // A LOD's record holds its entry (a few bytes), its chunk and its CRC, nothing else.
        const ChunkEntry& c = header->chunks[k];
        const std::uint64_t start = k == 0 ? info->header_bytes : info->lods[k - 1].byte_end;
        EXPECT_LE(c.chunk_offset - start, 16u) << k;
        EXPECT_EQ(c.chunk_offset + c.bytes + 4, end) << k;
    }
    // Without the base mesh's whole record there is nothing to decode or tell.
    const std::vector<std::uint8_t> short_of_lod0(
        stream.begin(), stream.begin() + static_cast<std::ptrdiff_t>(info->lods[0].byte_end - 1));
    EXPECT_EQ(decode(short_of_lod0).error().code, ErrorCode::truncated_stream);
    EXPECT_EQ(inspect(short_of_lod0).error().code, ErrorCode::truncated_stream);
}

// A reader that fetches the entries one by one (never a chunk) learns what inspect() learns
// from the whole stream, and each entry needs only its own bytes.
TEST(StreamFormat, TheLodTableReadsPieceByPiece) {
    const std::vector<std::uint8_t> stream = sample_stream();
    const auto whole = inspect(stream);
    ASSERT_TRUE(whole.ok());
    const std::size_t header = static_cast<std::size_t>(*header_size(stream));
    auto reader = LodTableReader::start(std::span<const std::uint8_t>(stream).first(header));
    ASSERT_TRUE(reader.ok()) << reader.error().message;
    EXPECT_EQ(reader->info().lod_count, whole->lods.size());
    while (!reader->done()) {
        const std::size_t at = static_cast<std::size_t>(reader->next_offset());
        // Too few bytes say so; the entry's own bytes are enough.
        Status s;
        std::size_t n = 0;
        for (; n <= stream.size() - at; ++n) {
            s = reader->read_next(std::span<const std::uint8_t>(stream).subspan(at, n));
            if (s.ok())
                break;
            ASSERT_EQ(s.error().code, ErrorCode::truncated_stream) << s.error().message;
        }
        ASSERT_TRUE(s.ok());
        EXPECT_LE(n, 16u);
    }
    ASSERT_EQ(reader->info().lods.size(), whole->lods.size());
    for (std::size_t k = 0; k < whole->lods.size(); ++k) {
        const LodInfo& a = reader->info().lods[k];
        const LodInfo& b = whole->lods[k];
        EXPECT_EQ(a.byte_end, b.byte_end);
        EXPECT_EQ(a.vertices, b.vertices);
        EXPECT_EQ(a.faces, b.faces);
        EXPECT_EQ(a.all_convex, b.all_convex);
        ASSERT_TRUE(a.distortion && b.distortion);
        EXPECT_EQ(a.distortion->rms, b.distortion->rms);
        EXPECT_EQ(a.distortion->hausdorff, b.distortion->hausdorff);
    }
}

TEST(StreamFormat, EveryLodHasAStoredDistortionOrNoneHas) {
    const auto with = inspect(sample_stream(true));
    ASSERT_TRUE(with.ok());
    for (const LodInfo& lod : with->lods) {
        ASSERT_TRUE(lod.distortion);
        EXPECT_GE(lod.distortion->hausdorff, lod.distortion->rms);
    }
    EXPECT_TRUE(with->options.measure_distortion);
    // Coarser LODs are farther from the input.
    EXPECT_GT(with->lods.front().distortion->rms, with->lods.back().distortion->rms);
    const auto without = inspect(sample_stream(false));
    ASSERT_TRUE(without.ok());
    for (const LodInfo& lod : without->lods)
        EXPECT_FALSE(lod.distortion);
    EXPECT_FALSE(without->options.measure_distortion);
}

TEST(StreamFormat, UnknownOptionalSectionsAreSkippedAndRequiredOnesRefused) {
    const std::vector<std::uint8_t> stream = sample_stream();
    const auto plain = decode(stream);
    ASSERT_TRUE(plain.ok());
    for (const int lod : {-1, 0, 2}) {
        SCOPED_TRACE(lod);
        const auto optional = decode(with_extra_section(stream, lod, 6, {1, 2, 3}));
        ASSERT_TRUE(optional.ok()) << optional.error().message;
        EXPECT_EQ(optional->mesh.positions, plain->mesh.positions);
        EXPECT_TRUE(optional->complete);

        const auto required = decode(with_extra_section(stream, lod, 7, {1, 2, 3}));
        ASSERT_FALSE(required.ok());
        EXPECT_EQ(required.error().code, ErrorCode::unsupported_version)
            << required.error().message;
    }
}

TEST(StreamFormat, BytesPastTheLastLodAreAnError) {
    std::vector<std::uint8_t> stream = sample_stream();
    stream.push_back(0);
    const auto decoded = decode(stream);
    ASSERT_FALSE(decoded.ok());
    EXPECT_EQ(decoded.error().code, ErrorCode::corrupt_stream);
    EXPECT_NE(decoded.error().message.find("after the last LOD"), std::string::npos)
        << decoded.error().message;
}

}  // namespace
}  // namespace pmc::codec

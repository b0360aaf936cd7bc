// The stream layout of format 5 (format.hpp): LOD 0 is the header and the base mesh alone and
// decodes without the table; the table's sections are skipped or refused by their tag; bytes
// past the last LOD are an error; distances are stored as 16-bit codes rounded up.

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

// The stream with its table replaced by one that has `extra` appended after the known
// sections (before the end marker), the header's table size and checksums made to match.
std::vector<std::uint8_t> with_extra_section(const std::vector<std::uint8_t>& stream,
                                             std::uint64_t tag, std::vector<std::uint8_t> payload) {
    auto header = read_header(stream);
    EXPECT_TRUE(header.ok());
    Header h = *header;
    std::vector<std::uint8_t> table = write_table(h);
    // Drop the end marker and the CRC, add the section, end the table again.
    table.resize(table.size() - 5);
    ByteWriter w;
    w.varint(tag);
    w.varint(payload.size());
    for (std::uint8_t b : payload)
        w.u8(b);
    w.varint(0);
    table.insert(table.end(), w.data().begin(), w.data().end());
    ByteWriter crc;
    crc.u32(crc32(table));
    table.insert(table.end(), crc.data().begin(), crc.data().end());
    h.table_bytes = table.size();
    std::vector<std::uint8_t> out = write_header(h);
    const auto base_begin = stream.begin() + static_cast<std::ptrdiff_t>(header->size);
    out.insert(out.end(), base_begin, base_begin + static_cast<std::ptrdiff_t>(h.chunks[0].bytes));
    out.insert(out.end(), table.begin(), table.end());
    out.insert(
        out.end(),
        stream.begin() + static_cast<std::ptrdiff_t>(header->table_offset() + header->table_bytes),
        stream.end());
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

TEST(StreamFormat, TheBaseMeshDecodesWithoutTheTable) {
    const std::vector<std::uint8_t> stream = sample_stream();
    const auto info = inspect(stream);
    ASSERT_TRUE(info.ok());
    const std::uint64_t lod0_end = info->lods[0].byte_end;
    auto header = read_header(stream);
    ASSERT_TRUE(header.ok());
    // LOD 0 ends where the table begins.
    EXPECT_EQ(lod0_end, header->table_offset());
    EXPECT_EQ(*header_size(stream), header->table_offset() + header->table_bytes);
    const std::vector<std::uint8_t> prefix(stream.begin(), stream.begin() + lod0_end);
    const auto decoded = decode(prefix);
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    EXPECT_EQ(decoded->lod, 0u);
    EXPECT_FALSE(decoded->complete);
    EXPECT_EQ(decoded->lod_count, info->lods.size());
    EXPECT_EQ(decoded->mesh.vertex_count(), info->lods[0].vertices);
    // inspect() needs the table and says how far it reaches.
    const auto partial = inspect(prefix);
    ASSERT_FALSE(partial.ok());
    EXPECT_EQ(partial.error().code, ErrorCode::truncated_stream);
    EXPECT_NE(partial.error().message.find(std::to_string(*header_size(stream))), std::string::npos)
        << partial.error().message;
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

    const auto optional = decode(with_extra_section(stream, 6, {1, 2, 3}));
    ASSERT_TRUE(optional.ok()) << optional.error().message;
    EXPECT_EQ(optional->mesh.positions, plain->mesh.positions);

    const auto required = decode(with_extra_section(stream, 7, {1, 2, 3}));
    ASSERT_FALSE(required.ok());
    EXPECT_EQ(required.error().code, ErrorCode::unsupported_version) << required.error().message;

    // A tag below the distortion section's comes out of order.
    const auto disordered = decode(with_extra_section(stream, 1, {}));
    ASSERT_FALSE(disordered.ok());
    EXPECT_EQ(disordered.error().code, ErrorCode::corrupt_stream);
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

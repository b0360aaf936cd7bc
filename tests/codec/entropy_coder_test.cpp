// The range coder and its models: what goes in comes out, in both directions of every model,
// and a decoder fed too few bytes says so instead of reading past its input.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "models.hpp"
#include "range_coder.hpp"

namespace pmc::codec {
namespace {

std::uint32_t next_random(std::uint64_t& state) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>(state >> 33);
}

TEST(RangeCoder, BitsAndRawBitsRoundTrip) {
    std::uint64_t seed = 1;
    std::vector<int> bits;
    std::vector<std::uint32_t> raws;
    RangeEncoder enc;
    BitModel skewed, fair;
    for (int i = 0; i < 20000; ++i) {
        const int b = (next_random(seed) % 10) == 0;  // ~10% ones
        bits.push_back(b);
        enc.encode_bit(skewed, b);
        const std::uint32_t raw = next_random(seed) & 0x1fff;
        raws.push_back(raw);
        enc.encode_raw_bits(raw, 13);
        enc.encode_bit(fair, static_cast<int>(raw & 1));
    }
    const auto bytes = enc.finish();
    // 20000 skewed bits cost ~0.47 bits each, the raw bits 14 each.
    EXPECT_LT(bytes.size(), (20000 * 14 + 20000 / 2) / 8 + 100);
    RangeDecoder dec(bytes);
    BitModel skewed_d, fair_d;
    for (int i = 0; i < 20000; ++i) {
        ASSERT_EQ(dec.decode_bit(skewed_d), bits[i]) << i;
        ASSERT_EQ(dec.decode_raw_bits(13), raws[i]) << i;
        ASSERT_EQ(dec.decode_bit(fair_d), static_cast<int>(raws[i] & 1)) << i;
    }
    EXPECT_FALSE(dec.overran());
}

TEST(RangeCoder, SignedAndUnsignedModelsRoundTripExtremes) {
    const std::vector<std::int32_t> values = {
        0, 1, -1, 2, -2, 1000, -1000, (1 << 30), -(1 << 30), 0x7fffffff, -0x7fffffff, 12345, -7};
    RangeEncoder enc;
    SignedModel s;
    UnsignedModel u;
    for (std::int32_t v : values) {
        s.encode(enc, v);
        u.encode(enc, static_cast<std::uint32_t>(v) * 2u);
    }
    u.encode(enc, 0xFFFFFFFFu);
    const auto bytes = enc.finish();
    RangeDecoder dec(bytes);
    SignedModel sd;
    UnsignedModel ud;
    for (std::int32_t v : values) {
        std::int32_t got;
        ASSERT_TRUE(sd.decode(dec, got));
        EXPECT_EQ(got, v);
        std::uint32_t ugot;
        ASSERT_TRUE(ud.decode(dec, ugot));
        EXPECT_EQ(ugot, static_cast<std::uint32_t>(v) * 2u);
    }
    std::uint32_t top;
    ASSERT_TRUE(ud.decode(dec, top));
    EXPECT_EQ(top, 0xFFFFFFFFu);
}

TEST(RangeCoder, DecoderReportsOverrunOnTruncatedInput) {
    RangeEncoder enc;
    BitModel m;
    for (int i = 0; i < 4000; ++i)
        enc.encode_raw_bits(static_cast<std::uint32_t>(i), 16);
    auto bytes = enc.finish();
    bytes.resize(bytes.size() / 2);
    RangeDecoder dec(bytes);
    for (int i = 0; i < 4000; ++i)
        dec.decode_raw_bits(16);
    EXPECT_TRUE(dec.overran());
    (void)m;
}

TEST(RangeCoder, EmptySessionDecodesAsNothing) {
    RangeEncoder enc;
    const auto bytes = enc.finish();
    EXPECT_LE(bytes.size(), 4u);
    RangeDecoder dec(bytes);
    EXPECT_FALSE(dec.overran());
}

}  // namespace
}  // namespace pmc::codec

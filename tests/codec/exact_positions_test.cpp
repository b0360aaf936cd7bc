// Exact positions: every coding restores every finite double bit for bit from its grid
// position (or from any other prediction, however far), automatic picks the coding the
// numbers were written in, and hostile bytes give an error or finite coordinates, never more
// of them than the caller asked for.

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "bounding_box.hpp"
#include "byte_io.hpp"
#include "exact_positions.hpp"
#include "quantize.hpp"

namespace pmc::codec {
namespace {

constexpr ExactCoding k_doubles_codings[] = {ExactCoding::automatic, ExactCoding::float64,
                                             ExactCoding::fixed_decimals,
                                             ExactCoding::significant_digits};

// What the decoder rebuilds for `exact`: each vertex's cell on the 12-bit grid over its box.
std::vector<Vec3d> grid_positions(const std::vector<Vec3d>& exact, int bits = 12) {
    const Grid grid = make_grid(bounding_box(exact), bits);
    std::vector<Vec3d> positions;
    for (const IVec3& cell : quantize(exact, grid))
        positions.push_back(grid.position(cell));
    return positions;
}

std::vector<std::uint8_t> encode(const std::vector<Vec3d>& exact,
                                 const std::vector<Vec3d>& predicted, ExactCoding coding) {
    ByteWriter out;
    const Status status = encode_exact_positions(exact, predicted, coding, out);
    EXPECT_TRUE(status.ok()) << status.error().message;
    return out.data();
}

bool same_bits(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3d)) == 0;
}

// Encodes in `coding`, decodes, and compares bit for bit; returns the bytes.
std::vector<std::uint8_t> expect_round_trip(const std::vector<Vec3d>& exact,
                                            const std::vector<Vec3d>& predicted,
                                            ExactCoding coding) {
    std::vector<std::uint8_t> bytes = encode(exact, predicted, coding);
    const Result<std::vector<Vec3d>> decoded = decode_exact_positions(bytes, predicted);
    EXPECT_TRUE(decoded.ok()) << decoded.error().message;
    if (decoded.ok()) {
        EXPECT_TRUE(same_bits(*decoded, exact)) << "coding " << static_cast<int>(coding);
    }
    return bytes;
}

void expect_round_trip_in_every_coding(const std::vector<Vec3d>& exact,
                                       const std::vector<Vec3d>& predicted) {
    for (ExactCoding coding : k_doubles_codings)
        expect_round_trip(exact, predicted, coding);
}

double parse(const std::string& text) {
    double v = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
    EXPECT_EQ(error, std::errc{}) << text;
    return v;
}

// n vertices whose coordinates are `format` (printf) applied to uniform values in
// [-scale, scale], parsed back: what a text exporter writes and a reader reads.
std::vector<Vec3d> text_positions(std::size_t n, const char* format, double scale,
                                  std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::vector<Vec3d> positions(n);
    for (Vec3d& p : positions) {
        for (double& c : p) {
            const double unit = static_cast<double>(random() >> 11) * 0x1p-53;  // [0, 1)
            char text[64];
            std::snprintf(text, sizeof text, format, (2 * unit - 1) * scale);
            c = parse(text);
        }
    }
    return positions;
}

// Any finite double, from its bit pattern: every exponent, subnormals, both zeros.
double random_finite_double(std::mt19937_64& random) {
    for (;;) {
        const std::uint64_t bits = random();
        double v;
        std::memcpy(&v, &bits, sizeof v);
        if (std::isfinite(v))
            return v;
    }
}

TEST(ExactPositions, ArbitraryBitPatternsRoundTripInEveryCoding) {
    std::mt19937_64 random(7);
    std::vector<Vec3d> exact(300);
    for (Vec3d& p : exact)
        p = {random_finite_double(random), random_finite_double(random),
             random_finite_double(random)};
    // The grid over such a box is clamped and overflows: predictions far from the values.
    expect_round_trip_in_every_coding(exact, grid_positions(exact));
}

TEST(ExactPositions, ComputedDoublesRoundTripInEveryCoding) {
    std::mt19937_64 random(11);
    std::vector<Vec3d> exact(500);
    for (Vec3d& p : exact) {
        for (double& c : p)
            c = std::sqrt(static_cast<double>(random() >> 11) * 0x1p-53) * 3 - 1;
    }
    expect_round_trip_in_every_coding(exact, grid_positions(exact));
    const std::vector<std::uint8_t> bytes =
        encode(exact, grid_positions(exact), ExactCoding::automatic);
    EXPECT_EQ(bytes[0], static_cast<std::uint8_t>(ExactCoding::float64));
}

TEST(ExactPositions, Float32ValuesPickFloat32) {
    std::mt19937_64 random(3);
    std::vector<Vec3d> exact(1000);
    for (Vec3d& p : exact) {
        for (double& c : p)
            c = static_cast<float>(static_cast<double>(random() >> 11) * 0x1p-53 * 200 - 100);
    }
    const std::vector<Vec3d> predicted = grid_positions(exact);
    const auto as_float32 = expect_round_trip(exact, predicted, ExactCoding::float32);
    const auto automatic = expect_round_trip(exact, predicted, ExactCoding::automatic);
    const auto as_float64 = expect_round_trip(exact, predicted, ExactCoding::float64);
    EXPECT_EQ(automatic, as_float32);
    EXPECT_EQ(automatic[0], static_cast<std::uint8_t>(ExactCoding::float32));
    // 24-bit significands against a 12-bit grid: about 12 bits a coordinate, not 41.
    EXPECT_LT(as_float32.size() * 8, exact.size() * 3 * 16);
    EXPECT_LT(2 * as_float32.size(), as_float64.size());
}

TEST(ExactPositions, Float32IsRefusedForDoublesThatAreNotFloats) {
    const std::vector<Vec3d> exact{{0.1, 0.5, 0.25}};
    ByteWriter out;
    const Status status = encode_exact_positions(exact, exact, ExactCoding::float32, out);
    ASSERT_FALSE(status.ok());
    EXPECT_EQ(status.error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(out.size(), 0u);
}

TEST(ExactPositions, FixedDecimalTextPicksFixedDecimals) {
    const std::vector<Vec3d> exact = text_positions(2000, "%.6f", 3.0, 5);
    const std::vector<Vec3d> predicted = grid_positions(exact);
    const auto automatic = expect_round_trip(exact, predicted, ExactCoding::automatic);
    const auto as_float64 = expect_round_trip(exact, predicted, ExactCoding::float64);
    expect_round_trip(exact, predicted, ExactCoding::significant_digits);
    ASSERT_GE(automatic.size(), 2u);
    EXPECT_EQ(automatic[0], static_cast<std::uint8_t>(ExactCoding::fixed_decimals));
    EXPECT_EQ(automatic[1], 6);
    // Half a 12-bit step is about 730 millionths here: about 11 bits a coordinate.
    EXPECT_LT(automatic.size() * 8, exact.size() * 3 * 13);
    EXPECT_LT(3 * automatic.size(), as_float64.size());
}

TEST(ExactPositions, SignificantDigitTextPicksSignificantDigits) {
    // %g over magnitudes from 10^-4 to 10^3: exponents that follow each value's magnitude,
    // values just below a power of ten predicted from a grid node above it.
    std::mt19937_64 random(9);
    std::vector<Vec3d> exact(2000);
    for (Vec3d& p : exact) {
        for (double& c : p) {
            const double unit = static_cast<double>(random() >> 11) * 0x1p-53;
            const double magnitude = std::pow(10.0, -4 + 7 * unit);
            char text[64];
            std::snprintf(text, sizeof text, "%.5g", random() % 2 ? magnitude : -magnitude);
            c = parse(text);
        }
    }
    const std::vector<Vec3d> predicted = grid_positions(exact, 16);
    const auto automatic = expect_round_trip(exact, predicted, ExactCoding::automatic);
    expect_round_trip(exact, predicted, ExactCoding::fixed_decimals);
    ASSERT_GE(automatic.size(), 2u);
    EXPECT_EQ(automatic[0], static_cast<std::uint8_t>(ExactCoding::significant_digits));
    EXPECT_EQ(automatic[1], 5);
}

TEST(ExactPositions, ExtremeValuesRoundTripInEveryCoding) {
    constexpr double k_max = std::numeric_limits<double>::max();
    constexpr double k_tiny = std::numeric_limits<double>::denorm_min();
    constexpr double k_normal = std::numeric_limits<double>::min();
    const std::vector<Vec3d> exact{{0.0, -0.0, 0.0},
                                   {-0.0, -0.0, -0.0},
                                   {k_tiny, -k_tiny, 3 * k_tiny},
                                   {k_normal, -k_normal, k_normal / 3},
                                   {k_max, -k_max, 1e308},
                                   {1e300, -1e-300, 1e22},
                                   {0x1p53, -0x1p53 - 2, 0x1p53 + 2},
                                   {0.1, 0.09999999999999999, 1e-22},
                                   {1e23, 123456789012345.0, 1.5e-5},
                                   {std::nextafter(1.0, 2.0), 0.3, -7.25}};
    // Predictions near, far, at the other extreme and at zero.
    std::vector<Vec3d> far(exact.size(), Vec3d{-k_max, k_max, 0.0});
    std::vector<Vec3d> zero(exact.size(), Vec3d{0.0, -0.0, 0.0});
    expect_round_trip_in_every_coding(exact, grid_positions(exact));
    expect_round_trip_in_every_coding(exact, far);
    expect_round_trip_in_every_coding(exact, zero);
    expect_round_trip_in_every_coding(exact, exact);
}

TEST(ExactPositions, FloatExtremesRoundTripAsFloat32) {
    constexpr float k_max = std::numeric_limits<float>::max();
    constexpr float k_tiny = std::numeric_limits<float>::denorm_min();
    const std::vector<Vec3d> exact{{0.0, -0.0, k_tiny}, {-k_tiny, k_max, -k_max}, {1, -1, 0.5}};
    const std::vector<Vec3d> huge(exact.size(), Vec3d{1e300, -1e300, 0.0});
    expect_round_trip(exact, grid_positions(exact), ExactCoding::float32);
    expect_round_trip(exact, huge, ExactCoding::float32);
    EXPECT_EQ(encode(exact, huge, ExactCoding::automatic)[0],
              static_cast<std::uint8_t>(ExactCoding::float32));
}

TEST(ExactPositions, DecimalTextWithOutliersAndNegativeZerosRoundTrips) {
    std::vector<Vec3d> exact = text_positions(500, "%.4f", 10.0, 13);
    std::mt19937_64 random(17);
    for (std::size_t i = 0; i < exact.size(); i += 7)
        exact[i][i % 3] = random_finite_double(random);  // escaped
    for (std::size_t i = 3; i < exact.size(); i += 11)
        exact[i][(i + 1) % 3] = -0.0;
    for (std::size_t i = 5; i < exact.size(); i += 13)
        exact[i][(i + 2) % 3] = parse("1.0000001");  // more decimals than the rest
    const std::vector<Vec3d> predicted = grid_positions(exact);
    expect_round_trip_in_every_coding(exact, predicted);
}

TEST(ExactPositions, NoVerticesRoundTrip) {
    const std::vector<Vec3d> none;
    for (ExactCoding coding : k_doubles_codings) {
        const auto bytes = encode(none, none, coding);
        const Result<std::vector<Vec3d>> decoded = decode_exact_positions(bytes, none);
        ASSERT_TRUE(decoded.ok());
        EXPECT_TRUE(decoded->empty());
    }
}

// Pins the format: a change to these bytes is a new format, which old streams must still
// decode as before.
TEST(ExactPositions, GoldenBytes) {
    const std::vector<Vec3d> exact{{0.125, -1.5, 2.0}, {-0.0, 0.75, 1024.0}};
    const std::vector<Vec3d> predicted{{0.12, -1.49, 2.01}, {0.001, 0.74, 1023.5}};
    const std::vector<std::vector<std::uint8_t>> golden{
        {0x01, 0x7f, 0xff, 0xf1, 0x1e, 0xb8, 0x9f, 0xff, 0xf2, 0x3d, 0x75, 0xff, 0xfe, 0x47, 0xaf,
         0xbf, 0xff, 0xf4, 0x95, 0xb1, 0x79, 0x8b, 0xce, 0xb3, 0xb9, 0x00, 0xa2, 0x10, 0x00},
        {0x02, 0xff, 0xff, 0x91, 0xdd, 0x9e, 0xb8, 0x51, 0xeb, 0xb9, 0x9f, 0x51, 0xdd,
         0xc2, 0x8f, 0x5c, 0x2b, 0x0a, 0x79, 0x1d, 0xdc, 0x28, 0xf5, 0xc2, 0xb0, 0xa7,
         0xff, 0x82, 0x1f, 0xb0, 0x93, 0x74, 0xbc, 0x6a, 0x87, 0x0b, 0x4e, 0x45, 0x47,
         0xae, 0x14, 0x7b, 0x94, 0xd8, 0x88, 0x00, 0x00, 0x00, 0x00},
        {0x03, 0x00, 0x6d, 0xc9, 0x38, 0x07, 0x59, 0x36},
        {0x04, 0x02, 0x57, 0x1f, 0xfa, 0x0e, 0x53, 0x16}};
    const ExactCoding codings[] = {ExactCoding::float32, ExactCoding::float64,
                                   ExactCoding::fixed_decimals, ExactCoding::significant_digits};
    for (std::size_t c = 0; c < golden.size(); ++c) {
        EXPECT_EQ(encode(exact, predicted, codings[c]), golden[c]) << "coding " << c + 1;
        const Result<std::vector<Vec3d>> decoded = decode_exact_positions(golden[c], predicted);
        ASSERT_TRUE(decoded.ok());
        EXPECT_TRUE(same_bits(*decoded, exact)) << "coding " << c + 1;
    }
}

TEST(ExactPositions, EncoderRefusesNonFiniteValuesAndMismatchedCounts) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<Vec3d> good{{1, 2, 3}};
    for (const std::vector<Vec3d>& bad :
         {std::vector<Vec3d>{{nan, 0, 0}}, std::vector<Vec3d>{{0, -inf, 0}},
          std::vector<Vec3d>{{1, 2, 3}, {4, 5, 6}}}) {
        ByteWriter out;
        const Status as_exact = encode_exact_positions(bad, good, ExactCoding::automatic, out);
        const Status as_predicted = encode_exact_positions(good, bad, ExactCoding::automatic, out);
        ASSERT_FALSE(as_exact.ok());
        ASSERT_FALSE(as_predicted.ok());
        EXPECT_EQ(as_exact.error().code, ErrorCode::invalid_argument);
        EXPECT_EQ(out.size(), 0u);
    }
}

TEST(ExactPositions, UnknownCodingsAndParametersAreCorrupt) {
    const std::vector<Vec3d> predicted{{1, 2, 3}};
    const std::vector<std::vector<std::uint8_t>> bad{{},  {0},     {5},    {255},  {3},
                                                     {4}, {3, 23}, {4, 0}, {4, 16}};
    for (const auto& bytes : bad) {
        const Result<std::vector<Vec3d>> decoded = decode_exact_positions(bytes, predicted);
        ASSERT_FALSE(decoded.ok());
        EXPECT_EQ(decoded.error().code, ErrorCode::corrupt_stream);
    }
}

// The decoder gives exactly as many coordinates as it is given predictions for: fewer than
// were coded is a prefix of the input, more is an error or finite values, never an over-read.
TEST(ExactPositions, DecodesAsManyVerticesAsPredicted) {
    const std::vector<Vec3d> exact = text_positions(100, "%.5f", 1.0, 21);
    std::vector<Vec3d> predicted = grid_positions(exact);
    const auto bytes = encode(exact, predicted, ExactCoding::automatic);
    const std::vector<Vec3d> first(predicted.begin(), predicted.begin() + 10);
    const Result<std::vector<Vec3d>> prefix = decode_exact_positions(bytes, first);
    ASSERT_TRUE(prefix.ok());
    EXPECT_TRUE(same_bits(*prefix, std::vector<Vec3d>(exact.begin(), exact.begin() + 10)));
    predicted.resize(100000, predicted.back());
    const Result<std::vector<Vec3d>> more = decode_exact_positions(bytes, predicted);
    if (more.ok()) {
        ASSERT_EQ(more->size(), predicted.size());
        for (const Vec3d& p : *more)
            ASSERT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
    }
}

// Decodes `bytes` from a copy of their own (so sanitizers see an over-read) and checks the
// contract: an error, or one finite coordinate triple per prediction.
void expect_error_or_finite(const std::vector<std::uint8_t>& bytes,
                            const std::vector<Vec3d>& predicted) {
    const std::vector<std::uint8_t> copy(bytes);
    const Result<std::vector<Vec3d>> decoded = decode_exact_positions(copy, predicted);
    if (!decoded.ok()) {
        EXPECT_EQ(decoded.error().code, ErrorCode::corrupt_stream);
        return;
    }
    ASSERT_EQ(decoded->size(), predicted.size());
    for (const Vec3d& p : *decoded)
        ASSERT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
}

// A small payload in each coding, with escapes, shifts and negative zeros in the decimal ones.
std::vector<std::pair<std::vector<std::uint8_t>, std::vector<Vec3d>>> sample_payloads() {
    std::vector<Vec3d> text = text_positions(40, "%.3f", 2.0, 23);
    text[3] = {-0.0, parse("0.12345678"), 1e-300};
    std::vector<Vec3d> floats = text;
    for (Vec3d& p : floats) {
        for (double& c : p)
            c = static_cast<float>(c);
    }
    std::vector<std::pair<std::vector<std::uint8_t>, std::vector<Vec3d>>> payloads;
    for (ExactCoding coding : k_doubles_codings) {
        const std::vector<Vec3d> predicted = grid_positions(text);
        payloads.emplace_back(encode(text, predicted, coding), predicted);
    }
    const std::vector<Vec3d> predicted = grid_positions(floats);
    payloads.emplace_back(encode(floats, predicted, ExactCoding::float32), predicted);
    return payloads;
}

TEST(ExactPositions, EveryTruncationIsAnErrorOrFinite) {
    for (const auto& [bytes, predicted] : sample_payloads()) {
        for (std::size_t size = 0; size < bytes.size(); ++size)
            expect_error_or_finite({bytes.begin(), bytes.begin() + size}, predicted);
    }
}

TEST(ExactPositions, EveryBitFlipIsAnErrorOrFinite) {
    for (const auto& [bytes, predicted] : sample_payloads()) {
        for (std::size_t at = 0; at < bytes.size(); ++at) {
            for (int bit = 0; bit < 8; ++bit) {
                std::vector<std::uint8_t> bad = bytes;
                bad[at] ^= static_cast<std::uint8_t>(1u << bit);
                expect_error_or_finite(bad, predicted);
            }
        }
    }
}

TEST(ExactPositions, RandomBytesAreAnErrorOrFinite) {
    std::mt19937_64 random(29);
    const std::vector<Vec3d> predicted = grid_positions(text_positions(50, "%.2f", 5.0, 31));
    for (int trial = 0; trial < 3000; ++trial) {
        std::vector<std::uint8_t> bytes(random() % 300);
        for (std::uint8_t& b : bytes)
            b = static_cast<std::uint8_t>(random());
        if (!bytes.empty())
            bytes[0] = static_cast<std::uint8_t>(1 + trial % 4);  // a known coding, mostly
        if (bytes.size() > 1 && bytes[0] >= 3)
            bytes[1] = static_cast<std::uint8_t>(1 + random() % 15);
        expect_error_or_finite(bytes, predicted);
    }
}

}  // namespace
}  // namespace pmc::codec

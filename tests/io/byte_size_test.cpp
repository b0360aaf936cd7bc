#include "pmc/io/byte_size.hpp"

#include <string>

#include <gtest/gtest.h>

namespace pmc::io {
namespace {

std::uint64_t parsed(std::string_view text) {
    const auto size = parse_byte_size(text);
    EXPECT_TRUE(size.ok()) << text << ": " << (size.ok() ? "" : size.error().message);
    return size.ok() ? *size : 0;
}

std::string failure(std::string_view text) {
    const auto size = parse_byte_size(text);
    EXPECT_FALSE(size.ok()) << text << " parsed as " << (size.ok() ? *size : 0);
    if (size.ok())
        return {};
    EXPECT_EQ(size.error().code, ErrorCode::invalid_argument);
    return size.error().message;
}

TEST(ByteSizeParsing, AcceptsPlainIntegers) {
    EXPECT_EQ(parsed("0"), 0u);
    EXPECT_EQ(parsed("1"), 1u);
    EXPECT_EQ(parsed("4096"), 4096u);
    EXPECT_EQ(parsed("007"), 7u);
    EXPECT_EQ(parsed("18446744073709551615"), UINT64_MAX);
}

TEST(ByteSizeParsing, DecimalSuffixesArePowersOfTen) {
    EXPECT_EQ(parsed("50k"), 50'000u);
    EXPECT_EQ(parsed("50K"), 50'000u);
    EXPECT_EQ(parsed("3M"), 3'000'000u);
    EXPECT_EQ(parsed("2G"), 2'000'000'000u);
}

TEST(ByteSizeParsing, BinarySuffixesArePowersOf1024) {
    EXPECT_EQ(parsed("50Ki"), 51'200u);
    EXPECT_EQ(parsed("50ki"), 51'200u);
    EXPECT_EQ(parsed("3Mi"), 3u << 20);
    EXPECT_EQ(parsed("2Gi"), 2ull << 30);
}

TEST(ByteSizeParsing, AcceptsATrailingB) {
    EXPECT_EQ(parsed("100B"), 100u);
    EXPECT_EQ(parsed("50kB"), 50'000u);
    EXPECT_EQ(parsed("50KiB"), 51'200u);
}

TEST(ByteSizeParsing, RejectsNegativeSizes) {
    EXPECT_NE(failure("-5").find("negative"), std::string::npos);
    EXPECT_NE(failure("-5k").find("negative"), std::string::npos);
}

TEST(ByteSizeParsing, RejectsGarbage) {
    for (const char* text : {"", "k", "abc", " 5", "5 ", "5.5k", "+5", "0x10", "5kk", "5iK", "5m",
                             "5g", "5Mib", "5T", "5 k"}) {
        const std::string message = failure(text);
        EXPECT_NE(message.find("invalid size '" + std::string(text) + "'"), std::string::npos)
            << message;
    }
    EXPECT_NE(failure("5x").find("unknown unit 'x'"), std::string::npos);
    EXPECT_NE(failure("").find("empty"), std::string::npos);
}

TEST(ByteSizeParsing, RejectsOverflow) {
    EXPECT_NE(failure("18446744073709551616").find("too large"), std::string::npos);
    EXPECT_NE(failure("99999999999999999999999").find("too large"), std::string::npos);
    EXPECT_NE(failure("18446744073709552k").find("too large"), std::string::npos);
    EXPECT_NE(failure("17179869184Gi").find("too large"), std::string::npos);
    EXPECT_EQ(parsed("17179869183Gi"), 17179869183ull << 30);
}

}  // namespace
}  // namespace pmc::io

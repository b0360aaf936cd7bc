// parse_range_header: RFC 9110 section 14 for one representation of known length.

#include <gtest/gtest.h>

#include "serve/byte_ranges.hpp"
#include "serve/http_message.hpp"

namespace pmc::cli::serve {
namespace {

RangeRequest parse(std::string_view header, std::uint64_t length = 1000) {
    return parse_range_header(header, length);
}

std::vector<ByteRange> ranges(std::string_view header, std::uint64_t length = 1000) {
    const RangeRequest request = parse(header, length);
    EXPECT_EQ(request.outcome, RangeOutcome::satisfiable) << header;
    return request.ranges;
}

TEST(ByteRanges, ClosedOpenEndedAndSuffixRanges) {
    EXPECT_EQ(ranges("bytes=0-499"), (std::vector<ByteRange>{{0, 499}}));
    EXPECT_EQ(ranges("bytes=500-"), (std::vector<ByteRange>{{500, 999}}));
    EXPECT_EQ(ranges("bytes=-200"), (std::vector<ByteRange>{{800, 999}}));
    EXPECT_EQ(ranges("bytes=999-999"), (std::vector<ByteRange>{{999, 999}}));
}

TEST(ByteRanges, RangesPastTheEndAreClippedAndLongSuffixesMeanTheWhole) {
    EXPECT_EQ(ranges("bytes=900-5000"), (std::vector<ByteRange>{{900, 999}}));
    EXPECT_EQ(ranges("bytes=-5000"), (std::vector<ByteRange>{{0, 999}}));
    EXPECT_EQ(ranges("bytes=0-99999999999999999999999"), (std::vector<ByteRange>{{0, 999}}));
}

TEST(ByteRanges, UnitIsCaseInsensitiveAndListsAllowSpacesAndEmptyElements) {
    EXPECT_EQ(ranges("Bytes=0-0"), (std::vector<ByteRange>{{0, 0}}));
    EXPECT_EQ(ranges("bytes=0-0 , ,\t 10-10,"), (std::vector<ByteRange>{{0, 0}, {10, 10}}));
}

TEST(ByteRanges, UnsatisfiableWhenNoRangeStartsInsideTheRepresentation) {
    EXPECT_EQ(parse("bytes=1000-").outcome, RangeOutcome::unsatisfiable);
    EXPECT_EQ(parse("bytes=1000-2000").outcome, RangeOutcome::unsatisfiable);
    EXPECT_EQ(parse("bytes=-0").outcome, RangeOutcome::unsatisfiable);
    EXPECT_EQ(parse("bytes=99999999999999999999999-").outcome, RangeOutcome::unsatisfiable);
    EXPECT_EQ(parse("bytes=0-10", 0).outcome, RangeOutcome::unsatisfiable);
    EXPECT_EQ(parse("bytes=-10", 0).outcome, RangeOutcome::unsatisfiable);
    EXPECT_TRUE(parse("bytes=2000-3000").ranges.empty());
}

TEST(ByteRanges, UnsatisfiableMembersOfASetAreDropped) {
    EXPECT_EQ(ranges("bytes=2000-3000,0-9"), (std::vector<ByteRange>{{0, 9}}));
}

TEST(ByteRanges, MalformedHeadersAndOtherUnitsAreIgnored) {
    for (const char* header :
         {"", "bytes", "bytes=", "bytes=,", "bytes=abc", "bytes=5-2", "bytes=1-2-3", "bytes=--5",
          "bytes=0-1,x", "items=0-5", "bytes 0-5", " bytes =0-5", "bytes=+1-2", "bytes=0x10-"}) {
        EXPECT_EQ(parse(header).outcome, RangeOutcome::whole) << '"' << header << '"';
    }
}

TEST(ByteRanges, OverlappingAndAdjacentRangesAreMergedInOrder) {
    EXPECT_EQ(ranges("bytes=500-599,0-99"), (std::vector<ByteRange>{{0, 99}, {500, 599}}));
    EXPECT_EQ(ranges("bytes=0-99,50-149"), (std::vector<ByteRange>{{0, 149}}));
    EXPECT_EQ(ranges("bytes=0-99,100-199"), (std::vector<ByteRange>{{0, 199}}));
    EXPECT_EQ(ranges("bytes=0-0,0-0,0-0"), (std::vector<ByteRange>{{0, 0}}));
    EXPECT_EQ(ranges("bytes=-100,900-"), (std::vector<ByteRange>{{900, 999}}));
}

TEST(ByteRanges, MoreSpecsThanTheLimitAreIgnored) {
    std::string header = "bytes=0-0";
    for (std::size_t i = 1; i < k_max_byte_ranges; ++i) {
        header += "," + std::to_string(2 * i) + "-" + std::to_string(2 * i);
    }
    EXPECT_EQ(ranges(header).size(), k_max_byte_ranges);
    EXPECT_EQ(parse(header + ",900-900").outcome, RangeOutcome::whole);
}

TEST(EntityTags, StrongComparisonRejectsWeakTagsAndWeakComparisonAcceptsThem) {
    const std::string tag = "\"abc\"";
    EXPECT_TRUE(etag_list_matches("\"abc\"", tag, TagComparison::strong));
    EXPECT_TRUE(etag_list_matches("\"x\", \"abc\"", tag, TagComparison::strong));
    EXPECT_TRUE(etag_list_matches("*", tag, TagComparison::strong));
    EXPECT_FALSE(etag_list_matches("W/\"abc\"", tag, TagComparison::strong));
    EXPECT_TRUE(etag_list_matches("W/\"abc\"", tag, TagComparison::weak));
    EXPECT_FALSE(etag_list_matches("\"abcd\"", tag, TagComparison::weak));
    EXPECT_FALSE(etag_list_matches("abc", tag, TagComparison::weak));
    EXPECT_FALSE(etag_list_matches("\"abc", tag, TagComparison::weak));
    EXPECT_FALSE(etag_list_matches("", tag, TagComparison::weak));
}

}  // namespace
}  // namespace pmc::cli::serve

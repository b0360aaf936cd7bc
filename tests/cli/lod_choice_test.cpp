#include "lod_choice.hpp"

#include <string>

#include <gtest/gtest.h>

namespace pmc::cli {
namespace {

// Three LODs ending at bytes 100, 250 and 400, with 10, 40 and 90 vertices.
codec::StreamInfo three_lods() {
    codec::StreamInfo info;
    info.lods = {{100, 10, 16, true}, {250, 40, 76, false}, {400, 90, 176, false}};
    info.vertices = 90;
    info.faces = 176;
    return info;
}

std::uint32_t chosen(const LodCriterion& criterion) {
    const auto lod = choose_lod(three_lods(), criterion);
    EXPECT_TRUE(lod.ok()) << (lod.ok() ? "" : lod.error().message);
    return lod.ok() ? *lod : UINT32_MAX;
}

TEST(LodChoice, FinestIsTheLastLod) {
    EXPECT_EQ(chosen(FinestLod{}), 2u);
}

TEST(LodChoice, ByteBudgetAtAByteEndGivesThatLod) {
    EXPECT_EQ(chosen(ByteBudget{100}), 0u);
    EXPECT_EQ(chosen(ByteBudget{250}), 1u);
    EXPECT_EQ(chosen(ByteBudget{400}), 2u);
}

TEST(LodChoice, OneByteBelowAByteEndGivesTheLodBefore) {
    EXPECT_EQ(chosen(ByteBudget{249}), 0u);
    EXPECT_EQ(chosen(ByteBudget{399}), 1u);
}

TEST(LodChoice, BudgetsBeyondTheStreamGiveTheFinestLod) {
    EXPECT_EQ(chosen(ByteBudget{401}), 2u);
    EXPECT_EQ(chosen(ByteBudget{UINT64_MAX}), 2u);
}

TEST(LodChoice, BudgetBelowTheBaseMeshNamesTheSmallestThatWorks) {
    for (std::uint64_t bytes : {0ull, 1ull, 99ull}) {
        const auto lod = choose_lod(three_lods(), ByteBudget{bytes});
        ASSERT_FALSE(lod.ok());
        EXPECT_EQ(lod.error().code, ErrorCode::limit_exceeded);
        EXPECT_NE(lod.error().message.find("needs 100 bytes"), std::string::npos)
            << lod.error().message;
        EXPECT_NE(lod.error().message.find(std::to_string(bytes) + " bytes"), std::string::npos);
    }
}

TEST(LodChoice, VertexBudget) {
    EXPECT_EQ(chosen(VertexBudget{10}), 0u);
    EXPECT_EQ(chosen(VertexBudget{39}), 0u);
    EXPECT_EQ(chosen(VertexBudget{40}), 1u);
    EXPECT_EQ(chosen(VertexBudget{1000}), 2u);
    const auto lod = choose_lod(three_lods(), VertexBudget{9});
    ASSERT_FALSE(lod.ok());
    EXPECT_EQ(lod.error().code, ErrorCode::limit_exceeded);
    EXPECT_NE(lod.error().message.find("has 10"), std::string::npos) << lod.error().message;
}

TEST(LodChoice, LodIndex) {
    EXPECT_EQ(chosen(LodIndex{0}), 0u);
    EXPECT_EQ(chosen(LodIndex{2}), 2u);
    const auto lod = choose_lod(three_lods(), LodIndex{3});
    ASSERT_FALSE(lod.ok());
    EXPECT_EQ(lod.error().code, ErrorCode::not_found);
    EXPECT_NE(lod.error().message.find("3 LODs (0..2)"), std::string::npos) << lod.error().message;
}

TEST(LodChoice, EmptyTableIsAnError) {
    const auto lod = choose_lod(codec::StreamInfo{}, FinestLod{});
    ASSERT_FALSE(lod.ok());
    EXPECT_EQ(lod.error().code, ErrorCode::corrupt_stream);
}

}  // namespace
}  // namespace pmc::cli

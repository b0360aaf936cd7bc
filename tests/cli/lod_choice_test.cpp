#include "lod_choice.hpp"

#include <string>

#include <gtest/gtest.h>

namespace pmc::cli {
namespace {

// Three LODs ending at bytes 100, 250 and 400, with 10, 40 and 90 vertices, RMS errors 0.02,
// 0.005 and 0.0001, maximum errors 0.1, 0.03 and 0.0005.
codec::StreamInfo three_lods() {
    codec::StreamInfo info;
    info.lods = {{100, 10, 16, true, false, codec::SurfaceDistance{0.02, 0.1}},
                 {250, 40, 76, false, false, codec::SurfaceDistance{0.005, 0.03}},
                 {400, 90, 176, false, false, codec::SurfaceDistance{0.0001, 0.0005}}};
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

ErrorBudget rms_within(double max, std::optional<std::uint64_t> bytes = std::nullopt) {
    return ErrorBudget{max, ErrorMeasure::rms, bytes};
}
ErrorBudget maximum_within(double max) {
    return ErrorBudget{max, ErrorMeasure::hausdorff, std::nullopt};
}

TEST(LodChoice, ErrorBudgetGivesTheCoarsestLodWithinIt) {
    EXPECT_EQ(chosen(rms_within(0.02)), 0u);
    EXPECT_EQ(chosen(rms_within(0.019)), 1u);
    EXPECT_EQ(chosen(rms_within(0.005)), 1u);
    EXPECT_EQ(chosen(rms_within(0.001)), 2u);
    EXPECT_EQ(chosen(maximum_within(0.05)), 1u);
    EXPECT_EQ(chosen(maximum_within(0.1)), 0u);
    const auto none = choose_lod(three_lods(), rms_within(0.00001));
    ASSERT_FALSE(none.ok());
    EXPECT_EQ(none.error().code, ErrorCode::limit_exceeded);
    EXPECT_NE(none.error().message.find("LOD 2) has 0.0001"), std::string::npos)
        << none.error().message;
}

TEST(LodChoice, ErrorAndByteBudgetsGiveTheFinestThatFitsIfItMeetsTheError) {
    EXPECT_EQ(chosen(rms_within(0.02, 300)), 1u);
    EXPECT_EQ(chosen(rms_within(0.001, 400)), 2u);
    const auto too_few = choose_lod(three_lods(), rms_within(0.001, 300));
    ASSERT_FALSE(too_few.ok());
    EXPECT_EQ(too_few.error().code, ErrorCode::limit_exceeded);
    EXPECT_NE(too_few.error().message.find("LOD 2 meets it and needs 400 bytes"), std::string::npos)
        << too_few.error().message;
    EXPECT_NE(too_few.error().message.find("0.005"), std::string::npos) << too_few.error().message;
    const auto nothing_fits = choose_lod(three_lods(), rms_within(0.02, 50));
    ASSERT_FALSE(nothing_fits.ok());
    EXPECT_NE(nothing_fits.error().message.find("needs 100 bytes"), std::string::npos);
}

TEST(LodChoice, ErrorBudgetNeedsStoredErrors) {
    codec::StreamInfo info = three_lods();
    for (codec::LodInfo& lod : info.lods)
        lod.distortion.reset();
    const auto lod = choose_lod(info, rms_within(0.01));
    ASSERT_FALSE(lod.ok());
    EXPECT_EQ(lod.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(lod.error().message.find("stores no per-LOD errors"), std::string::npos);
}

TEST(LodChoice, EmptyTableIsAnError) {
    const auto lod = choose_lod(codec::StreamInfo{}, FinestLod{});
    ASSERT_FALSE(lod.ok());
    EXPECT_EQ(lod.error().code, ErrorCode::corrupt_stream);
}

}  // namespace
}  // namespace pmc::cli

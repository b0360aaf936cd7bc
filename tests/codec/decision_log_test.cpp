// The encoder's decision log: coding a log later must give exactly the session a decoder
// reads back with the same models, in either lane, and leave the models where a decoder's
// end up; the lane choice must be the lane that codes smaller.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "decision_log.hpp"
#include "lod_models.hpp"
#include "range_coder.hpp"

namespace pmc::codec {
namespace {

std::uint32_t next_random(std::uint64_t& state) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>(state >> 33);
}

// A mixed log: connectivity symbols (lane 0 in face[0], lane 1 in face[1 + predicted]),
// residuals in the signed models (as decisions in `tangential`, as whole values in `normal`,
// the way the chunk pass logs them), raw runs of up to 31 bits. `lane1_knows` makes lane 1's
// contexts predict the symbol, so lane 1 should code it in fewer bits.
struct Script {
    std::vector<int> symbols;
    std::vector<std::int32_t> residuals;
    std::vector<std::int32_t> values;
    std::vector<std::uint32_t> raws;
    std::vector<int> raw_counts;
};

Script make_script(std::uint64_t seed, int n) {
    Script s;
    for (int i = 0; i < n; ++i) {
        s.symbols.push_back(static_cast<int>(next_random(seed) % 3 == 0));
        s.residuals.push_back(static_cast<std::int32_t>(next_random(seed) % 61) - 30);
        // Whole values up to 2^20 in magnitude, so they reach the raw mantissa bits.
        const int width = static_cast<int>(next_random(seed) % 21);
        const std::uint32_t draw = next_random(seed);
        const std::int32_t magnitude =
            width == 0 ? 0 : static_cast<std::int32_t>(draw >> (32 - width));
        s.values.push_back(next_random(seed) % 2 ? -magnitude : magnitude);
        const int count = 1 + static_cast<int>(next_random(seed) % 31);
        s.raw_counts.push_back(count);
        s.raws.push_back(next_random(seed) & ((1u << count) - 1u));
    }
    return s;
}

// `names` only names models: logging never adapts them.
DecisionLog log_script(const Script& s, LodModels& names, bool lane1_knows) {
    DecisionLog log(names);
    for (std::size_t i = 0; i < s.symbols.size(); ++i) {
        const int predicted = lane1_knows ? s.symbols[i] : 0;
        log.encode_lane_bit(names.face[0], names.face[1 + predicted], s.symbols[i]);
        names.tangential.encode(log, s.residuals[i]);
        log.encode_signed(names.normal, s.values[i]);
        log.encode_raw_bits(s.raws[i], s.raw_counts[i]);
    }
    return log;
}

// Decodes what `lane` coded, with the same model choices; returns false on any mismatch.
bool decode_script(const std::vector<std::uint8_t>& bytes, const Script& s, int lane,
                   bool lane1_knows, LodModels& models) {
    RangeDecoder dec(bytes);
    if (static_cast<int>(dec.decode_raw_bits(1)) != lane)
        return false;
    for (std::size_t i = 0; i < s.symbols.size(); ++i) {
        const int predicted = lane1_knows ? s.symbols[i] : 0;
        BitModel& model = lane == 0 ? models.face[0] : models.face[1 + predicted];
        if (dec.decode_bit(model) != s.symbols[i])
            return false;
        std::int32_t r = 0;
        if (!models.tangential.decode(dec, r) || r != s.residuals[i])
            return false;
        if (!models.normal.decode(dec, r) || r != s.values[i])
            return false;
        if (dec.decode_raw_bits(s.raw_counts[i]) != s.raws[i])
            return false;
    }
    return !dec.overran();
}

TEST(DecisionLog, EitherLaneDecodesBackAndLeavesTheDecodersModelState) {
    const Script script = make_script(7, 3000);
    LodModels layout;
    const DecisionLog log = log_script(script, layout, true);
    const LodModels fresh;
    EXPECT_EQ(0, std::memcmp(&layout, &fresh, sizeof(LodModels)));
    // Start from a state that is not fresh, as every chunk after the first does.
    LodModels start;
    for (int i = 0; i < 50; ++i)
        start.face[i % 4].adapt(i % 3 == 0);
    for (int lane = 0; lane < 2; ++lane) {
        LodModels encoder_models = start;
        const DecisionLog::Coded coded = log.code(lane, true, encoder_models);
        LodModels decoder_models = start;
        EXPECT_TRUE(decode_script(coded.bytes, script, lane, true, decoder_models)) << lane;
        EXPECT_EQ(0, std::memcmp(&encoder_models, &decoder_models, sizeof(LodModels))) << lane;
        EXPECT_GT(coded.connectivity_bits, 0);
        EXPECT_GT(coded.geometry_bits, coded.connectivity_bits);
    }
}

TEST(DecisionLog, CheaperLaneIsTheOneThatCodesSmaller) {
    const Script script = make_script(11, 3000);
    LodModels layout, fresh;
    for (const bool lane1_knows : {true, false}) {
        const DecisionLog log = log_script(script, layout, lane1_knows);
        LodModels m0 = fresh, m1 = fresh;
        const std::size_t size0 = log.code(0, true, m0).bytes.size();
        const std::size_t size1 = log.code(1, true, m1).bytes.size();
        const int lane = log.cheaper_lane(fresh);
        if (lane1_knows) {
            // The symbols are free in lane 1 and cost ~0.9 bit each in lane 0.
            EXPECT_EQ(lane, 1);
            EXPECT_LT(size1 + 200, size0);
        } else {
            // Lane 1 codes the symbols in a model with the same history as lane 0's: a tie,
            // which goes to lane 0.
            EXPECT_EQ(lane, 0);
            EXPECT_EQ(size0, size1);
        }
    }
}

}  // namespace
}  // namespace pmc::codec

#pragma once
// The encoder's record of one LOD chunk's binary decisions, coded later (encoder only).
//
// The encoder makes LODs finest first, but the chunk models carry over coarsest first
// (lod_models.hpp): when it makes a chunk, the model state that chunk must start from does not
// exist yet. So the chunk pass logs every decision with the models it names, and once the
// base mesh is reached the logs are range-coded coarsest first, each from the state the
// previous one left. A connectivity symbol is logged with two models, one per lane: lane 0
// codes the chunk without connectivity prediction, lane 1 with it (Section 4.1's per-LOD
// switch); the encoder measures both (cheaper_lane) and codes the cheaper one.
//
// Memory: one 32-bit entry per connectivity symbol (one per face and per patch edge of each
// LOD) and two per residual component, which code() expands into the component's decisions
// (its unary class, mantissa and sign bits) -- before, every decision had an entry of its own.

#include <cstdint>
#include <vector>

#include "large_array.hpp"
#include "lod_models.hpp"
#include "models.hpp"
#include "range_coder.hpp"

namespace pmc::codec {

class DecisionLog {
  public:
    // Models are named by their position in `layout`; code() and cheaper_lane() take any
    // LodModels.
    explicit DecisionLog(const LodModels& layout)
        : m_layout(reinterpret_cast<const unsigned char*>(&layout)) {}

    // The coder interface of models.hpp: a decision in the same model in both lanes.
    void encode_bit(const BitModel& model, int bit) {
        m_entries.push_back(k_shared | (bit ? k_one_bit : 0u) | id(model));
    }
    void encode_raw_bits(std::uint32_t value, int count);
    // A whole value in a SignedModel: code() makes the model's decisions.
    void encode_signed(const SignedModel& model, std::int32_t value) {
        m_entries.push_back(k_signed | id(model));
        m_entries.push_back(static_cast<std::uint32_t>(value));
    }
    // A connectivity symbol: lane 0 codes it in `plain`, lane 1 in `predicted`.
    void encode_lane_bit(const BitModel& plain, const BitModel& predicted, int bit) {
        m_entries.push_back(k_lane | (bit ? k_one_bit : 0u) | id(plain) |
                            (id(predicted) << k_id_bits));
    }

    struct Coded {
        std::vector<std::uint8_t> bytes;  // a complete range-coder session
        double connectivity_bits = 0;     // information content of the lane symbols
        double geometry_bits = 0;         // the rest of the coded size
    };
    // Which lane codes the log in fewer bits from `models` (ties go to lane 0). Only the
    // connectivity symbols differ between the lanes, and the rest adapts the same models the
    // same way in both, so only those are measured: O(connectivity symbols).
    int cheaper_lane(const LodModels& models) const;
    // Codes the log as `lane` would, adapting `models` exactly as the decoder will. With
    // `flag`, the session starts with one raw bit naming the lane (the chunk's prediction
    // switch).
    Coded code(int lane, bool flag, LodModels& models) const;

    void reserve(std::size_t entries) { m_entries.reserve(entries); }
    void release() { LargeVector<std::uint32_t>().swap(m_entries); }

  private:
    static constexpr int k_id_bits = 14;
    static constexpr std::uint32_t k_id_mask = (1u << k_id_bits) - 1;
    static constexpr std::uint32_t k_one_bit = 1u << 29;
    static constexpr std::uint32_t k_kind_mask = 3u << 30;
    static constexpr std::uint32_t k_shared = 0u << 30;
    static constexpr std::uint32_t k_lane = 1u << 30;
    static constexpr std::uint32_t k_raw = 2u << 30;     // value in bits 0-15, count - 1 in 16-19
    static constexpr std::uint32_t k_signed = 3u << 30;  // the next entry is the value
    static constexpr int k_raw_chunk = 16;
    static_assert(k_lod_model_count <= k_id_mask, "model ids must fit in an entry");

    // A model's position in the layout, in BitModels (a SignedModel by its first BitModel).
    template <typename Model>
    std::uint32_t id(const Model& model) const {
        return static_cast<std::uint32_t>(
            (reinterpret_cast<const unsigned char*>(&model) - m_layout) / sizeof(BitModel));
    }

    const unsigned char* m_layout;
    LargeVector<std::uint32_t> m_entries;
};

}  // namespace pmc::codec

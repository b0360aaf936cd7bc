#include "decision_log.hpp"

namespace pmc::codec {

void DecisionLog::encode_raw_bits(std::uint32_t value, int count) {
    // Most significant bits first, in pieces of at most 16 bits.
    while (count > 0) {
        const int piece = count < k_raw_chunk ? count : k_raw_chunk;
        count -= piece;
        const std::uint32_t bits = (value >> count) & ((1u << piece) - 1u);
        m_entries.push_back(k_raw | (static_cast<std::uint32_t>(piece - 1) << 16) | bits);
    }
}

int DecisionLog::cheaper_lane(const LodModels& models) const {
    LodModels lanes[2] = {models, models};
    BitModel* model[2] = {reinterpret_cast<BitModel*>(&lanes[0]),
                          reinterpret_cast<BitModel*>(&lanes[1])};
    double bits[2] = {0, 0};
    for (std::size_t i = 0; i < m_entries.size(); ++i) {
        const std::uint32_t e = m_entries[i];
        if ((e & k_kind_mask) != k_lane) {
            if ((e & k_kind_mask) == k_signed)
                ++i;  // skip the value
            continue;
        }
        const int bit = (e & k_one_bit) ? 1 : 0;
        bits[0] += measure_bit(model[0][e & k_id_mask], bit);
        bits[1] += measure_bit(model[1][(e >> k_id_bits) & k_id_mask], bit);
    }
    return bits[1] < bits[0] ? 1 : 0;
}

DecisionLog::Coded DecisionLog::code(int lane, bool flag, LodModels& models) const {
    // The models as an array, in the order id() numbers them (lod_models.hpp asserts the
    // struct is BitModels only).
    BitModel* model = reinterpret_cast<BitModel*>(&models);
    unsigned char* base = reinterpret_cast<unsigned char*>(&models);
    const int lane_shift = lane == 0 ? 0 : k_id_bits;
    RangeEncoder enc;
    if (flag)
        enc.encode_raw_bits(static_cast<std::uint32_t>(lane), 1);
    double connectivity = 0;
    for (std::size_t i = 0; i < m_entries.size(); ++i) {
        const std::uint32_t e = m_entries[i];
        const int bit = (e & k_one_bit) ? 1 : 0;
        switch (e & k_kind_mask) {
            case k_lane: {
                BitModel& m = model[(e >> lane_shift) & k_id_mask];
                connectivity += bit_cost(m, bit);
                enc.encode_bit(m, bit);
                break;
            }
            case k_raw:
                enc.encode_raw_bits(e & 0xFFFFu, static_cast<int>((e >> 16) & 0xFu) + 1);
                break;
            case k_signed: {
                // The entry names the SignedModel member of `models` by its first BitModel.
                auto* signed_model =
                    reinterpret_cast<SignedModel*>(base + (e & k_id_mask) * sizeof(BitModel));
                signed_model->encode(enc, static_cast<std::int32_t>(m_entries[++i]));
                break;
            }
            default:
                enc.encode_bit(model[e & k_id_mask], bit);
                break;
        }
    }
    Coded out;
    out.connectivity_bits = connectivity;
    out.bytes = enc.finish();
    // The rest of the coded size (the coder stores no per-symbol costs).
    const double total = 8.0 * static_cast<double>(out.bytes.size()) - (flag ? 1 : 0);
    out.geometry_bits = total > connectivity ? total - connectivity : 0;
    return out;
}

}  // namespace pmc::codec

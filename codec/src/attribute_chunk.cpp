#include "attribute_chunk.hpp"

#include <cstdint>

#include <algorithm>
#include <utility>

#include "attribute_plan.hpp"
#include "models.hpp"
#include "symbol_io.hpp"

namespace pmc::codec {
namespace {

std::uint32_t zigzag(std::uint32_t residual) {
    const auto r = static_cast<std::int32_t>(residual);
    return (static_cast<std::uint32_t>(r) << 1) ^ static_cast<std::uint32_t>(r >> 31);
}
std::uint32_t unzigzag(std::uint32_t z) {
    return (z >> 1) ^ (0u - (z & 1));
}

Error ran_out(const char* what) {
    return make_error(ErrorCode::corrupt_stream, std::string("attribute chunk: ") + what);
}

// The ring's prediction of every channel: the rounded mean of its rows, but for normals.
void ring_prediction(const CodeRows& known, std::span<const std::uint32_t> ring,
                     std::vector<std::uint32_t>& predicted,
                     std::vector<std::pair<std::uint32_t, std::uint32_t>>& nodes) {
    predicted.assign(known.channels, 0);
    if (ring.empty())
        return;
    for (std::uint32_t c = 0; c < known.channels; ++c) {
        std::uint64_t sum = 0;
        for (const std::uint32_t id : ring)
            sum += known.codes[static_cast<std::size_t>(id) * known.channels + c];
        predicted[c] = static_cast<std::uint32_t>((sum + ring.size() / 2) / ring.size());
    }
    for (const NormalChannels& n : known.normals) {
        nodes.clear();
        for (const std::uint32_t id : ring) {
            const std::uint32_t* row = known.codes.data() + std::size_t{id} * known.channels;
            nodes.emplace_back(row[n.first], row[n.first + 1]);
        }
        std::sort(nodes.begin(), nodes.end());
        double sum[3] = {0, 0, 0};
        for (const auto& [u, v] : nodes) {
            double normal[3];
            octahedral_normal(u, v, n.bits, normal);
            for (int k = 0; k < 3; ++k)
                sum[k] += normal[k];
        }
        if (sum[0] != 0 || sum[1] != 0 || sum[2] != 0)
            octahedral_codes(sum, n.bits, predicted[n.first], predicted[n.first + 1]);
    }
}

// The row that predicts row r of a sequence whose first row is `first` (see the header), or
// SIZE_MAX for none (zeros).
std::size_t predicting_row(std::size_t r, std::size_t first,
                           std::span<const std::uint32_t> references) {
    if (!references.empty() && references[r - first] != k_previous_row)
        return first + references[r - first];
    return r == first ? SIZE_MAX : r - 1;
}

}  // namespace

std::vector<std::uint8_t> encode_code_sequence(const CodeRows& rows, const CodeRows* predictions,
                                               std::span<const std::uint32_t> references) {
    SymbolWriter writer;
    std::vector<UnsignedModel> models(rows.channels);
    for (std::size_t r = 0; r < rows.rows(); ++r) {
        const std::size_t from = predicting_row(r, 0, references);
        for (std::uint32_t c = 0; c < rows.channels; ++c) {
            const std::uint32_t predicted = predictions != nullptr ? predictions->row(r)[c]
                                            : from == SIZE_MAX     ? 0
                                                                   : rows.row(from)[c];
            std::uint32_t z = zigzag(rows.row(r)[c] - predicted);
            (void)writer.uint(models[c], z);
        }
    }
    return writer.encoder().finish();
}

Status decode_code_sequence(std::span<const std::uint8_t> bytes, std::size_t count, CodeRows& rows,
                            const CodeRows* predictions,
                            std::span<const std::uint32_t> references) {
    SymbolReader reader(bytes);
    std::vector<UnsignedModel> models(rows.channels);
    const std::size_t first = rows.rows();
    rows.codes.reserve(rows.codes.size() + count * rows.channels);
    for (std::size_t r = first; r < first + count; ++r) {
        const std::size_t from = predicting_row(r, first, references);
        if (from != SIZE_MAX && from >= r)
            return ran_out("a row predicted by a later one");
        for (std::uint32_t c = 0; c < rows.channels; ++c) {
            std::uint32_t z = 0;
            if (!reader.uint(models[c], z))
                return ran_out("the rows run past their bytes");
            const std::uint32_t predicted =
                predictions != nullptr ? predictions->codes[(r - first) * rows.channels + c]
                : from == SIZE_MAX     ? 0
                                       : rows.codes[from * rows.channels + c];
            rows.codes.push_back(predicted + unzigzag(z));
        }
    }
    return {};
}

std::vector<std::uint8_t> encode_ring_codes(const CodeRows& known,
                                            std::span<const std::uint32_t> centres,
                                            std::span<const std::uint32_t> ring_offsets,
                                            std::span<const std::uint32_t> ring_ids) {
    SymbolWriter writer;
    std::vector<UnsignedModel> models(known.channels);
    std::vector<std::uint32_t> predicted;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> nodes;
    for (std::size_t i = 0; i < centres.size(); ++i) {
        const std::span<const std::uint32_t> ring =
            ring_ids.subspan(ring_offsets[i], ring_offsets[i + 1] - ring_offsets[i]);
        ring_prediction(known, ring, predicted, nodes);
        for (std::uint32_t c = 0; c < known.channels; ++c) {
            std::uint32_t z = zigzag(known.row(centres[i])[c] - predicted[c]);
            (void)writer.uint(models[c], z);
        }
    }
    return writer.encoder().finish();
}

Status decode_ring_codes(std::span<const std::uint8_t> bytes,
                         std::span<const std::uint32_t> ring_offsets,
                         std::span<const std::uint32_t> ring_ids, CodeRows& known) {
    SymbolReader reader(bytes);
    std::vector<UnsignedModel> models(known.channels);
    std::vector<std::uint32_t> row(known.channels), predicted;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> nodes;
    for (std::size_t i = 0; i + 1 < ring_offsets.size(); ++i) {
        const std::span<const std::uint32_t> ring =
            ring_ids.subspan(ring_offsets[i], ring_offsets[i + 1] - ring_offsets[i]);
        for (const std::uint32_t id : ring) {
            if (id >= known.rows())
                return ran_out("a ring names a vertex not decoded yet");
        }
        ring_prediction(known, ring, predicted, nodes);
        for (std::uint32_t c = 0; c < known.channels; ++c) {
            std::uint32_t z = 0;
            if (!reader.uint(models[c], z))
                return ran_out("the inserted vertices' rows run past their bytes");
            row[c] = predicted[c] + unzigzag(z);
        }
        known.codes.insert(known.codes.end(), row.begin(), row.end());
    }
    return {};
}

}  // namespace pmc::codec

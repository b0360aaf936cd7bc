#pragma once
// The attributes' part of a chunk (format.hpp): rows of codes (attribute_plan.hpp), one range-coder
// session, every channel residual-coded with an adaptive model of its own (UnsignedModel over the
// zigzag of the residual, taken modulo 2^32 so that any code round-trips).
//   sequence: rows in order, each predicted by the row before it (the first by zeros), by a
//             named earlier row, or by the matching row of `predictions` when given: the restore
//             LOD's explicit rows.
//   rings:    a LOD's inserted vertices in insertion order, each predicted by the rounded mean of
//             its ring (the vertices of the patch face it is inserted into, which the decoder has
//             already decoded), as the position is predicted by the patch's barycentre; and the
//             base mesh's vertices, each by its neighbours decoded before it.
// Work: O(rows * channels + ring sizes * channels).

#include <cstdint>
#include <span>
#include <vector>

#include "pmc/codec/status.hpp"

namespace pmc::codec {

// Two channels of a row that hold an octahedral normal (attribute_plan.hpp), from `first`.
struct NormalChannels {
    std::uint32_t first = 0;
    int bits = 0;
};

struct CodeRows {
    std::uint32_t channels = 0;
    // Ring predictions of these channels are the code of the ring's summed normals (in the
    // order of their codes, so both sides add them alike) rather than the mean of their codes,
    // which the map's folds would spoil.
    std::vector<NormalChannels> normals;
    std::vector<std::uint32_t> codes;  // rows() * channels
    std::size_t rows() const { return channels == 0 ? 0 : codes.size() / channels; }
    std::span<const std::uint32_t> row(std::size_t r) const {
        return {codes.data() + r * channels, channels};
    }
};

// `references`, when not empty, names for each row an earlier row of the sequence to be
// predicted by instead of the row before it (k_previous_row: the row before).
inline constexpr std::uint32_t k_previous_row = 0xffffffffu;
std::vector<std::uint8_t> encode_code_sequence(const CodeRows& rows,
                                               const CodeRows* predictions = nullptr,
                                               std::span<const std::uint32_t> references = {});
// Appends `count` rows to `rows` (whose channels are set; `predictions`, when given, has `count`
// rows of as many channels; references as above, each before its row). corrupt_stream when the
// session runs out before they are all read.
Status decode_code_sequence(std::span<const std::uint8_t> bytes, std::size_t count, CodeRows& rows,
                            const CodeRows* predictions = nullptr,
                            std::span<const std::uint32_t> references = {});

// Ring i is ring_ids[ring_offsets[i] .. ring_offsets[i + 1]), rows of `known`; the row coded for
// it is known.row(centres[i]).
std::vector<std::uint8_t> encode_ring_codes(const CodeRows& known,
                                            std::span<const std::uint32_t> centres,
                                            std::span<const std::uint32_t> ring_offsets,
                                            std::span<const std::uint32_t> ring_ids);
// Appends one row per ring to `known`; every ring id must be a row already there (the decoder's
// rings are of earlier vertices). corrupt_stream when the session runs out.
Status decode_ring_codes(std::span<const std::uint8_t> bytes,
                         std::span<const std::uint32_t> ring_offsets,
                         std::span<const std::uint32_t> ring_ids, CodeRows& known);

}  // namespace pmc::codec

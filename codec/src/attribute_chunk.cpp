#include "attribute_chunk.hpp"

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

// Rounded mean of channel c over the ring's rows.
std::uint32_t ring_mean(const CodeRows& known, std::span<const std::uint32_t> ring,
                        std::uint32_t c) {
    if (ring.empty())
        return 0;
    std::uint64_t sum = 0;
    for (const std::uint32_t id : ring)
        sum += known.codes[static_cast<std::size_t>(id) * known.channels + c];
    return static_cast<std::uint32_t>((sum + ring.size() / 2) / ring.size());
}

}  // namespace

std::vector<std::uint8_t> encode_code_sequence(const CodeRows& rows, const CodeRows* predictions) {
    SymbolWriter writer;
    std::vector<UnsignedModel> models(rows.channels);
    for (std::size_t r = 0; r < rows.rows(); ++r) {
        for (std::uint32_t c = 0; c < rows.channels; ++c) {
            const std::uint32_t previous = predictions != nullptr ? predictions->row(r)[c]
                                           : r == 0               ? 0
                                                                  : rows.row(r - 1)[c];
            std::uint32_t z = zigzag(rows.row(r)[c] - previous);
            (void)writer.uint(models[c], z);
        }
    }
    return writer.encoder().finish();
}

Status decode_code_sequence(std::span<const std::uint8_t> bytes, std::size_t count, CodeRows& rows,
                            const CodeRows* predictions) {
    SymbolReader reader(bytes);
    std::vector<UnsignedModel> models(rows.channels);
    const std::size_t first = rows.rows();
    rows.codes.reserve(rows.codes.size() + count * rows.channels);
    for (std::size_t r = first; r < first + count; ++r) {
        for (std::uint32_t c = 0; c < rows.channels; ++c) {
            std::uint32_t z = 0;
            if (!reader.uint(models[c], z))
                return ran_out("the rows run past their bytes");
            const std::uint32_t previous = predictions != nullptr
                                               ? predictions->codes[(r - first) * rows.channels + c]
                                           : r == first ? 0
                                                        : rows.codes[(r - 1) * rows.channels + c];
            rows.codes.push_back(previous + unzigzag(z));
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
    for (std::size_t i = 0; i < centres.size(); ++i) {
        const std::span<const std::uint32_t> ring =
            ring_ids.subspan(ring_offsets[i], ring_offsets[i + 1] - ring_offsets[i]);
        for (std::uint32_t c = 0; c < known.channels; ++c) {
            std::uint32_t z = zigzag(known.row(centres[i])[c] - ring_mean(known, ring, c));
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
    std::vector<std::uint32_t> row(known.channels);
    for (std::size_t i = 0; i + 1 < ring_offsets.size(); ++i) {
        const std::span<const std::uint32_t> ring =
            ring_ids.subspan(ring_offsets[i], ring_offsets[i + 1] - ring_offsets[i]);
        for (const std::uint32_t id : ring) {
            if (id >= known.rows())
                return ran_out("a ring names a vertex not decoded yet");
        }
        for (std::uint32_t c = 0; c < known.channels; ++c) {
            std::uint32_t z = 0;
            if (!reader.uint(models[c], z))
                return ran_out("the inserted vertices' rows run past their bytes");
            row[c] = ring_mean(known, ring, c) + unzigzag(z);
        }
        known.codes.insert(known.codes.end(), row.begin(), row.end());
    }
    return {};
}

}  // namespace pmc::codec

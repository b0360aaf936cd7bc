#pragma once
// Which LOD of a stream answers a request: a LOD index, a byte budget (how many leading bytes
// of the stream may be read), a vertex budget or an error budget (the LOD's stored distance to
// the input). Shared by `pmc decode` and pmc-get.

#include <cstdint>
#include <optional>
#include <variant>

#include "pmc/codec/codec.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::cli {

struct FinestLod {};  // the full-resolution mesh
struct LodIndex {
    std::uint32_t index = 0;
};
struct ByteBudget {
    std::uint64_t bytes = 0;  // a prefix of this many bytes
};
struct VertexBudget {
    std::uint64_t vertices = 0;
};
enum class ErrorMeasure { rms, hausdorff };
struct ErrorBudget {
    double max = 0;  // relative to the input's bounding-box diagonal, as the stream stores it
    ErrorMeasure measure = ErrorMeasure::rms;
    std::optional<std::uint64_t> bytes;  // within this many bytes as well
};

using LodCriterion = std::variant<FinestLod, LodIndex, ByteBudget, VertexBudget, ErrorBudget>;

// The index of the LOD the criterion picks: the finest LOD whose byte end (or vertex count) is
// within the budget; the given index when it exists. Fails with not_found for an index past the
// last LOD, and with limit_exceeded when even the base mesh (LOD 0) exceeds the budget; the
// message then gives the smallest budget that works. corrupt_stream when the table is empty.
// An error budget picks the coarsest LOD whose stored error is at most `max` (limit_exceeded,
// naming the finest LOD's error, when none is); with `bytes` too, the finest LOD within the
// bytes, and limit_exceeded when its error is above `max` (the message says which LOD would
// meet it and what it needs). invalid_argument when the stream stores no errors.
Result<std::uint32_t> choose_lod(const codec::StreamInfo& info, const LodCriterion& criterion);

}  // namespace pmc::cli

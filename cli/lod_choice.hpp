#pragma once
// Which LOD of a stream answers a request: a LOD index, a byte budget (how many leading bytes
// of the stream may be read) or a vertex budget. Shared by `pmc decode` and pmc-get.

#include <cstdint>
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

using LodCriterion = std::variant<FinestLod, LodIndex, ByteBudget, VertexBudget>;

// The index of the LOD the criterion picks: the finest LOD whose byte end (or vertex count) is
// within the budget; the given index when it exists. Fails with not_found for an index past the
// last LOD, and with limit_exceeded when even the base mesh (LOD 0) exceeds the budget; the
// message then gives the smallest budget that works. corrupt_stream when the table is empty.
Result<std::uint32_t> choose_lod(const codec::StreamInfo& info, const LodCriterion& criterion);

}  // namespace pmc::cli

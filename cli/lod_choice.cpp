#include "lod_choice.hpp"

#include <optional>
#include <string>

namespace pmc::cli {

namespace {

// The finest LOD for which `fits` holds. The table is coarsest first, but no order is assumed.
template <typename Fits>
std::optional<std::uint32_t> finest_that_fits(const codec::StreamInfo& info, Fits fits) {
    std::optional<std::uint32_t> best;
    for (std::size_t k = 0; k < info.lods.size(); ++k) {
        if (fits(info.lods[k]))
            best = static_cast<std::uint32_t>(k);
    }
    return best;
}

std::string lod_range(const codec::StreamInfo& info) {
    return std::to_string(info.lods.size()) + " LODs (0.." + std::to_string(info.lods.size() - 1) +
           ")";
}

}  // namespace

Result<std::uint32_t> choose_lod(const codec::StreamInfo& info, const LodCriterion& criterion) {
    if (info.lods.empty()) {
        return make_error(ErrorCode::corrupt_stream, "the stream's LOD table is empty");
    }
    const codec::LodInfo& base = info.lods.front();
    if (std::holds_alternative<FinestLod>(criterion)) {
        return static_cast<std::uint32_t>(info.lods.size() - 1);
    }
    if (const auto* lod = std::get_if<LodIndex>(&criterion)) {
        if (lod->index >= info.lods.size()) {
            return make_error(ErrorCode::not_found, "there is no LOD " +
                                                        std::to_string(lod->index) +
                                                        ": the stream has " + lod_range(info));
        }
        return lod->index;
    }
    if (const auto* budget = std::get_if<ByteBudget>(&criterion)) {
        const auto best = finest_that_fits(
            info, [&](const codec::LodInfo& lod) { return lod.byte_end <= budget->bytes; });
        if (!best) {
            return make_error(ErrorCode::limit_exceeded,
                              "no LOD fits in " + std::to_string(budget->bytes) +
                                  " bytes: the base mesh (LOD 0) needs " +
                                  std::to_string(base.byte_end) + " bytes");
        }
        return *best;
    }
    const auto& budget = std::get<VertexBudget>(criterion);
    const auto best = finest_that_fits(
        info, [&](const codec::LodInfo& lod) { return lod.vertices <= budget.vertices; });
    if (!best) {
        return make_error(ErrorCode::limit_exceeded, "no LOD has at most " +
                                                         std::to_string(budget.vertices) +
                                                         " vertices: the base mesh (LOD 0) has " +
                                                         std::to_string(base.vertices));
    }
    return *best;
}

}  // namespace pmc::cli

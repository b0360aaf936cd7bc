#include "lod_choice.hpp"

#include <cstdio>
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

std::string number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", value);
    return text;
}

double error_of(const codec::LodInfo& lod, ErrorMeasure measure) {
    return measure == ErrorMeasure::rms ? lod.distortion->rms : lod.distortion->hausdorff;
}

const char* measure_name(ErrorMeasure measure) {
    return measure == ErrorMeasure::rms ? "RMS error" : "maximum error";
}

// The coarsest LOD whose error is within the budget.
std::optional<std::uint32_t> coarsest_within(const codec::StreamInfo& info,
                                             const ErrorBudget& budget) {
    for (std::size_t k = 0; k < info.lods.size(); ++k) {
        if (error_of(info.lods[k], budget.measure) <= budget.max)
            return static_cast<std::uint32_t>(k);
    }
    return std::nullopt;
}

Result<std::uint32_t> choose_by_error(const codec::StreamInfo& info, const ErrorBudget& budget) {
    for (const codec::LodInfo& lod : info.lods) {
        if (!lod.distortion) {
            return make_error(ErrorCode::invalid_argument,
                              "the stream stores no per-LOD errors (it was encoded without "
                              "measuring them); ask by bytes, vertices or LOD index instead");
        }
    }
    const std::string within = " at most " + number(budget.max);
    const std::optional<std::uint32_t> meets = coarsest_within(info, budget);
    if (!budget.bytes) {
        if (!meets) {
            return make_error(ErrorCode::limit_exceeded,
                              std::string("no LOD has a ") + measure_name(budget.measure) + within +
                                  ": the finest (LOD " + std::to_string(info.lods.size() - 1) +
                                  ") has " + number(error_of(info.lods.back(), budget.measure)));
        }
        return *meets;
    }
    PMC_TRY_ASSIGN(const std::uint32_t fits, choose_lod(info, ByteBudget{*budget.bytes}));
    const double error = error_of(info.lods[fits], budget.measure);
    if (error <= budget.max)
        return fits;
    std::string message = "the finest LOD within " + std::to_string(*budget.bytes) +
                          " bytes (LOD " + std::to_string(fits) + ") has a " +
                          measure_name(budget.measure) + " of " + number(error) + ", above " +
                          number(budget.max);
    if (meets) {
        message += "; LOD " + std::to_string(*meets) + " meets it and needs " +
                   std::to_string(info.lods[*meets].byte_end) + " bytes";
    } else {
        message += info.complete() ? "; no LOD meets it" : "; no LOD within the bytes meets it";
    }
    return make_error(ErrorCode::limit_exceeded, message);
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
    if (const auto* error = std::get_if<ErrorBudget>(&criterion))
        return choose_by_error(info, *error);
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

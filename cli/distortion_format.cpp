#include "distortion_format.hpp"

#include <cstdio>

namespace pmc::cli {
namespace {

std::string cell(double value, bool present, int width) {
    char text[32];
    if (present)
        std::snprintf(text, sizeof text, "%*.3g", width, value);
    else
        std::snprintf(text, sizeof text, "%*s", width, "-");
    return text;
}

}  // namespace

void write_distortion_fields(JsonWriter& json,
                             const std::optional<codec::SurfaceDistance>& distortion) {
    json.key("rms");
    distortion ? json.value(distortion->rms) : json.null();
    json.key("hausdorff");
    distortion ? json.value(distortion->hausdorff) : json.null();
}

std::string distortion_cells(const std::optional<codec::SurfaceDistance>& distortion, int width) {
    const bool present = distortion.has_value();
    return cell(present ? distortion->rms : 0, present, width) +
           cell(present ? distortion->hausdorff : 0, present, width);
}

}  // namespace pmc::cli

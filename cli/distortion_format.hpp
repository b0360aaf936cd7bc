#pragma once
// How the commands print a LOD's stored distance to the input (codec::LodInfo::distortion):
// JSON fields `rms` and `hausdorff` (relative to the input's bounding-box diagonal; null when
// the stream stores none), and fixed-width text cells for the LOD tables of `pmc info` and
// `pmc show`.

#include <optional>
#include <string>

#include "json_writer.hpp"
#include "pmc/codec/distance.hpp"

namespace pmc::cli {

void write_distortion_fields(JsonWriter& json,
                             const std::optional<codec::SurfaceDistance>& distortion);

// " rms 1.23e-04 max 5.6e-03" as two right-aligned cells of `width` each ("-" when absent).
std::string distortion_cells(const std::optional<codec::SurfaceDistance>& distortion, int width);

}  // namespace pmc::cli

#pragma once
// How the readers word their errors, so that every message names the file, the element and
// the problem in the same way:
//   "bunny.obj: line 12: face 7: vertex index 0 is invalid (OBJ indices start at 1)"
//   "igea.ply: vertex 5 (binary body): coordinate y is NaN"
//   "cube.off: header declares 8 vertices and 6 faces, but only 40 bytes follow"
// The file part is left out when the caller gave no name.

#include <cstdint>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"

namespace pmc::io::detail {

// "name: problem"
Error file_error(ErrorCode code, const std::string& name, std::string_view problem);

// "name: line N: problem" (text formats; `line` is 1-based)
Error line_error(ErrorCode code, const std::string& name, std::uint64_t line,
                 std::string_view problem);

// "name: element I (binary body): problem" (binary PLY, where there are no lines)
Error record_error(ErrorCode code, const std::string& name, std::string_view element,
                   std::uint64_t index, std::string_view problem);

// Words for a scanner result, e.g. "expected a vertex index, found 'x1'".
std::string describe_bad_number(std::string_view expected, std::string_view quoted_token,
                                bool out_of_range);

}  // namespace pmc::io::detail

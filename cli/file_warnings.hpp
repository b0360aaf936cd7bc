#pragma once
// The warnings pmc and pmc-get print when a file and a mesh differ: what a source held that pmc
// does not keep (pmc encode, pmc add), and what an output format cannot hold (pmc decode,
// pmc-get). One line each, on stderr, the file and items escaped:
//   warning: bunny.obj: not kept: OBJ normals (vn, 2,503 lines); OBJ groups (g, 1 line)
//   warning: out.off: not written: OFF cannot hold lines (3 lines dropped)
// A command that warns still succeeds: the user is told, and the archive keeps what pmc keeps.

#include <iosfwd>
#include <string_view>

#include "pmc/io/mesh_file.hpp"

namespace pmc::cli {

enum class Loss { not_kept, not_written };

// Writes the warning line to `out` when `items` is not empty.
void warn_loss(std::ostream& out, std::string_view file, Loss loss, const io::NotKept& items);

}  // namespace pmc::cli

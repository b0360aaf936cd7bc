#pragma once
// Atomic output for commands: a file appears complete under its name or not at all. Bytes go to
// a temporary file in the same directory (so the rename cannot cross file systems), which is
// flushed to disk and then renamed over the target. On any failure the temporary is removed and
// an existing file at the target is left untouched. Meshes use pmc::io::write_mesh_file, which
// follows the same rule.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

#include "pmc/codec/status.hpp"

namespace pmc::cli {

// Fails with io_error naming `path` and the system's reason.
Status write_file_atomically(const std::filesystem::path& path,
                             std::span<const std::uint8_t> bytes);
Status write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace pmc::cli

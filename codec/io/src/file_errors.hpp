#pragma once
// How the file layer words its errors: "<what> '<path>': <the system's reason>", the code
// chosen from errno (see file.hpp). Paths go in as they are; printable() applies where the
// message is shown.

#include <filesystem>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"

namespace pmc::io::detail {

// "'path'".
std::string quoted(const std::filesystem::path& path);

// not_found for ENOENT, no_space for ENOSPC and EDQUOT, io_error otherwise.
ErrorCode code_for_errno(int error_number);

// "<what> 'path': strerror(error_number)" with code_for_errno's code.
Error system_error(std::string_view what, const std::filesystem::path& path, int error_number);

}  // namespace pmc::io::detail

#include "file_errors.hpp"

#include <cerrno>
#include <cstring>

#include "pmc/io/printable.hpp"  // quoted()

namespace pmc::io::detail {

std::string quoted(const std::filesystem::path& path) {
    return io::quoted(path.native());
}

ErrorCode code_for_errno(int error_number) {
    switch (error_number) {
        case ENOENT:
            return ErrorCode::not_found;
        case ENOSPC:
        case EDQUOT:
            return ErrorCode::no_space;
        default:
            return ErrorCode::io_error;
    }
}

Error system_error(std::string_view what, const std::filesystem::path& path, int error_number) {
    std::string message(what);
    message += " ";
    message += quoted(path);
    message += ": ";
    message += std::strerror(error_number);
    return make_error(code_for_errno(error_number), std::move(message));
}

}  // namespace pmc::io::detail

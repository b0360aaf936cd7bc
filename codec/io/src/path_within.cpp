// Path containment (file.hpp): the one rule for "is this path inside that directory".
#include <system_error>

#include "pmc/io/file.hpp"

namespace pmc::io {

namespace {

// Absolute and lexically normal, without a trailing separator ("/a/b/" -> "/a/b").
std::filesystem::path normal_absolute(const std::filesystem::path& path) {
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(path, ec);
    if (ec)
        absolute = path;
    absolute = absolute.lexically_normal();
    if (!absolute.has_filename() && absolute.has_relative_path())
        absolute = absolute.parent_path();
    return absolute;
}

}  // namespace

bool is_within(const std::filesystem::path& path, const std::filesystem::path& directory) {
    const std::filesystem::path relative =
        normal_absolute(path).lexically_relative(normal_absolute(directory));
    return !relative.empty() && *relative.begin() != "..";
}

std::optional<std::filesystem::path> relative_within(const std::filesystem::path& path,
                                                     const std::filesystem::path& directory) {
    const std::filesystem::path relative =
        normal_absolute(path).lexically_relative(normal_absolute(directory));
    if (relative.empty() || *relative.begin() == ".." || relative == ".")
        return std::nullopt;
    return relative;
}

}  // namespace pmc::io

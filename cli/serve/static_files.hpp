#pragma once
// The viewer's files, read into memory once at start-up. A request reaches one of them only by
// an exact name in this table: no request path is ever joined to a directory or handed to the
// file system, so nothing outside the viewer folder can be served, whatever the path says.
// Only regular files directly in the folder whose names are [A-Za-z0-9._-]+ and do not start
// with a dot are taken (no subfolders, no links followed outside: the folder is the project's
// build output or its installed share/pmc/viewer).

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "http_message.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::cli::serve {

struct StaticFile {
    std::string content;
    std::string content_type;
    std::string etag;  // quoted XXH3-64 of the content
};

class StaticFiles {
  public:
    StaticFiles() = default;

    // Reads every eligible file of `directory`. io_error naming the folder or file on failure,
    // limit_exceeded past 256 files or 64 MiB in all.
    static Result<StaticFiles> load(const std::filesystem::path& directory);

    // `name` is the request path without its leading '/' ("" is index.html). For GET and HEAD;
    // nullopt when no such file. Answers If-None-Match with 304. Cache-Control is no-cache (a
    // rebuilt viewer is seen at once; the ETag makes revalidation cheap).
    std::optional<HttpResponse> respond(std::string_view name, const HttpRequest& request) const;

    std::size_t size() const { return m_files.size(); }

  private:
    std::map<std::string, StaticFile, std::less<>> m_files;
};

// The Content-Type for a file name by its extension (application/octet-stream if unknown).
std::string content_type_for(std::string_view name);

}  // namespace pmc::cli::serve

#include "static_files.hpp"

#include <fstream>
#include <iterator>
#include <system_error>

#include "pmc/storage/source_stamp.hpp"

namespace pmc::cli::serve {

namespace {

constexpr std::size_t k_max_files = 256;
constexpr std::uintmax_t k_max_total_bytes = 64u << 20;

bool is_servable_name(std::string_view name) {
    if (name.empty() || name.front() == '.') {
        return false;
    }
    for (char c : name) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
        if (!ok) {
            return false;
        }
    }
    return true;
}

Result<std::string> read_whole(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) {
        return make_error(ErrorCode::io_error, path.string() + ": cannot read viewer file");
    }
    return content;
}

}  // namespace

std::string content_type_for(std::string_view name) {
    static constexpr std::pair<std::string_view, std::string_view> k_types[] = {
        {".html", "text/html; charset=utf-8"},
        {".js", "text/javascript; charset=utf-8"},
        {".mjs", "text/javascript; charset=utf-8"},
        {".css", "text/css; charset=utf-8"},
        {".wasm", "application/wasm"},
        {".json", "application/json"},
        {".png", "image/png"},
        {".svg", "image/svg+xml"},
        {".ico", "image/x-icon"},
        {".txt", "text/plain; charset=utf-8"},
    };
    for (const auto& [extension, type] : k_types) {
        if (name.size() > extension.size() && name.ends_with(extension)) {
            return std::string(type);
        }
    }
    return "application/octet-stream";
}

Result<StaticFiles> StaticFiles::load(const std::filesystem::path& directory) {
    std::error_code error;
    std::filesystem::directory_iterator it(directory, error);
    if (error) {
        return make_error(
            ErrorCode::io_error,
            directory.string() + ": cannot list the viewer folder: " + error.message());
    }
    StaticFiles files;
    std::uintmax_t total = 0;
    for (const std::filesystem::directory_entry& entry : it) {
        const std::string name = entry.path().filename().string();
        if (!is_servable_name(name) || !entry.is_regular_file(error)) {
            continue;
        }
        total += entry.file_size(error);
        if (files.m_files.size() == k_max_files || total > k_max_total_bytes) {
            return make_error(ErrorCode::limit_exceeded,
                              directory.string() + ": more than 256 files or 64 MiB to serve");
        }
        PMC_TRY_ASSIGN(std::string content, read_whole(entry.path()));
        StaticFile file;
        file.etag = "\"" + storage::hash_to_hex(storage::content_hash(content)) + "\"";
        file.content = std::move(content);
        file.content_type = content_type_for(name);
        files.m_files.emplace(name, std::move(file));
    }
    return files;
}

std::optional<HttpResponse> StaticFiles::respond(std::string_view name,
                                                 const HttpRequest& request) const {
    const auto found = m_files.find(name.empty() ? std::string_view("index.html") : name);
    if (found == m_files.end()) {
        return std::nullopt;
    }
    const StaticFile& file = found->second;
    HttpResponse response;
    response.add_header("ETag", file.etag);
    response.add_header("Cache-Control", "no-cache");
    if (request.if_none_match &&
        etag_list_matches(*request.if_none_match, file.etag, TagComparison::weak)) {
        response.status = 304;
        return response;
    }
    response.add_header("Content-Type", file.content_type);
    if (file.content_type.starts_with("text/html")) {
        // The page runs only its own scripts and WebAssembly, loads nothing from elsewhere.
        response.add_header("Content-Security-Policy",
                            "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; "
                            "object-src 'none'; base-uri 'none'; frame-ancestors 'none'");
    }
    response.set_body(file.content, request.method);
    return response;
}

}  // namespace pmc::cli::serve

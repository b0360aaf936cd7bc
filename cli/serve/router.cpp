#include "router.hpp"

#include <charconv>
#include <sstream>

#include <spdlog/spdlog.h>

#include "catalog_json.hpp"
#include "json_writer.hpp"
#include "request_target.hpp"
#include "stream_response.hpp"

namespace pmc::cli::serve {

namespace {

constexpr std::string_view k_models_path = "/api/models";
constexpr std::string_view k_streams_prefix = "/streams/";

HttpResponse json_error(unsigned status, std::string_view message, Method method) {
    std::ostringstream out;
    JsonWriter json(out, JsonStyle::compact);
    json.begin_object();
    json.field("error", message);
    json.end_object();
    return json_response(status, out.str(), method);
}

unsigned status_for(ErrorCode code) {
    switch (code) {
        case ErrorCode::not_found:
            return 404;
        case ErrorCode::invalid_argument:
            return 400;
        default:
            return 500;
    }
}

// A query parameter as a count in [low, high]; `fallback` when absent.
Result<std::size_t> count_parameter(std::string_view query, std::string_view name,
                                    std::size_t fallback, std::size_t low, std::size_t high) {
    PMC_TRY_ASSIGN(const std::optional<std::string> text, query_parameter(query, name));
    if (!text) {
        return fallback;
    }
    std::size_t value = 0;
    const auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), value);
    if (error != std::errc() || end != text->data() + text->size() || value < low || value > high) {
        return make_error(ErrorCode::invalid_argument,
                          std::string(name) + " must be a whole number from " +
                              std::to_string(low) + " to " + std::to_string(high));
    }
    return value;
}

}  // namespace

HttpResponse Router::handle(const HttpRequest& request) {
    if (request.method == Method::other) {
        HttpResponse refused = text_response(405, "only GET and HEAD are served", Method::get);
        refused.add_header("Allow", "GET, HEAD");
        return refused;
    }
    const auto target = split_target(request.target);
    if (!target.ok()) {
        return text_response(400, target.error().message, request.method);
    }
    const std::string& path = target->path;
    if (path == k_models_path) {
        return list_models(request, target->query);
    }
    if (path.starts_with(k_models_path) && path[k_models_path.size()] == '/') {
        return show_model(request, std::string_view(path).substr(k_models_path.size() + 1));
    }
    if (path.starts_with(k_streams_prefix)) {
        return stream(request, std::string_view(path).substr(k_streams_prefix.size()));
    }
    if (path.starts_with("/api/")) {
        return json_error(404, "no such API path: " + path, request.method);
    }
    if (auto file = m_files.respond(std::string_view(path).substr(1), request)) {
        return std::move(*file);
    }
    return text_response(404, "not found: " + path.substr(0, 200), request.method);
}

HttpResponse Router::list_models(const HttpRequest& request, std::string_view query) {
    const auto offset = count_parameter(query, "offset", 0, 0, SIZE_MAX);
    const auto limit = count_parameter(query, "limit", k_default_page, 1, k_max_page);
    if (!offset.ok() || !limit.ok()) {
        return json_error(400, (offset.ok() ? limit.error() : offset.error()).message,
                          request.method);
    }
    std::unique_lock lock(m_catalog_mutex);
    auto entries = m_catalog.list();
    lock.unlock();
    if (!entries.ok()) {
        spdlog::error("{}", entries.error().message);
        return json_error(500, entries.error().message, request.method);
    }
    const std::size_t total = entries->size();
    const std::size_t first = std::min(*offset, total);
    const std::size_t end = first + std::min(*limit, total - first);
    std::ostringstream out;
    JsonWriter json(out, JsonStyle::compact);
    json.begin_object();
    json.field("total", static_cast<std::uint64_t>(total));
    json.field("offset", static_cast<std::uint64_t>(*offset));
    json.field("limit", static_cast<std::uint64_t>(*limit));
    json.key("models");
    write_entry_array(json, {entries->begin() + first, entries->begin() + end});
    json.end_object();
    return json_response(200, out.str(), request.method);
}

HttpResponse Router::show_model(const HttpRequest& request, std::string_view encoded_name) {
    const auto name = percent_decode(encoded_name);
    if (!name.ok()) {
        return json_error(400, name.error().message, request.method);
    }
    std::unique_lock lock(m_catalog_mutex);
    const auto entry = m_catalog.find(*name);
    lock.unlock();
    if (!entry.ok()) {
        return json_error(status_for(entry.error().code), entry.error().message, request.method);
    }
    std::ostringstream out;
    JsonWriter json(out, JsonStyle::compact);
    json.begin_object();
    write_show_fields(json, *entry);
    json.key("stream_url");
    if (entry->stream) {
        json.value(std::string(k_streams_prefix) + entry->stream->location);
    } else {
        json.null();
    }
    json.end_object();
    return json_response(200, out.str(), request.method);
}

HttpResponse Router::stream(const HttpRequest& request, std::string_view location) {
    // Only names of the store's own form reach the store (32 hex digits + ".pmc"): no
    // separators, no dots but the extension's.
    if (!storage::StreamStore::is_location(location)) {
        return text_response(404, "no such stream", request.method);
    }
    const auto reader = m_store.open_reader(location);
    if (!reader.ok()) {
        return text_response(
            reader.error().code == ErrorCode::not_found ? 404 : 500,
            reader.error().code == ErrorCode::not_found ? "no such stream" : "cannot read stream",
            request.method);
    }
    const std::string_view hash = location.substr(0, location.find('.'));
    auto response = stream_response(request, *reader, hash);
    if (!response.ok()) {
        spdlog::error("{}", response.error().message);
        return text_response(500, "cannot read stream", request.method);
    }
    return std::move(*response);
}

}  // namespace pmc::cli::serve

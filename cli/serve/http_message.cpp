#include "http_message.hpp"

namespace pmc::cli::serve {

namespace {

bool is_ows(char c) {
    return c == ' ' || c == '\t';
}

}  // namespace

HttpResponse text_response(unsigned status, std::string_view text, Method method) {
    HttpResponse response;
    response.status = status;
    response.add_header("Content-Type", "text/plain; charset=utf-8");
    response.add_header("Cache-Control", "no-store");
    response.set_body(std::string(text) + "\n", method);
    return response;
}

HttpResponse json_response(unsigned status, std::string json, Method method) {
    HttpResponse response;
    response.status = status;
    response.add_header("Content-Type", "application/json");
    response.add_header("Cache-Control", "no-cache");
    response.set_body(std::move(json), method);
    return response;
}

bool etag_list_matches(std::string_view header, std::string_view etag, TagComparison comparison) {
    std::size_t at = 0;
    while (at < header.size()) {
        while (at < header.size() && (is_ows(header[at]) || header[at] == ',')) {
            ++at;
        }
        if (at >= header.size()) {
            break;
        }
        if (header[at] == '*') {
            return true;
        }
        bool weak = false;
        if (header.compare(at, 2, "W/") == 0) {
            weak = true;
            at += 2;
        }
        if (at >= header.size() || header[at] != '"') {
            return false;  // not an entity-tag: the field is invalid, nothing matches
        }
        const std::size_t close = header.find('"', at + 1);
        if (close == std::string_view::npos) {
            return false;
        }
        const std::string_view tag = header.substr(at, close - at + 1);
        if (tag == etag && (!weak || comparison == TagComparison::weak)) {
            return true;
        }
        at = close + 1;
    }
    return false;
}

}  // namespace pmc::cli::serve

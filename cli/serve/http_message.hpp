#pragma once
// The HTTP request and response as the router sees them, independent of the HTTP library:
// the server (http_server.hpp) fills an HttpRequest from the wire and writes the HttpResponse
// back, so routing, ranges and conditionals are plain functions that tests call directly.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pmc::cli::serve {

enum class Method { get, head, other };

struct HttpRequest {
    Method method = Method::get;
    std::string target;  // the request-target as received ("/api/models?limit=10")
    // The request headers the router reads; nullopt when absent.
    std::optional<std::string> range, if_range, if_match, if_none_match;
};

struct HttpResponse {
    unsigned status = 200;
    std::vector<std::pair<std::string, std::string>> headers;  // besides Content-Length
    std::string body;  // empty for HEAD; content_length is what a GET would carry
    std::uint64_t content_length = 0;

    void add_header(std::string name, std::string value) {
        headers.emplace_back(std::move(name), std::move(value));
    }
    // Sets the body and content_length; for HEAD keeps the length and drops the bytes.
    void set_body(std::string bytes, Method method) {
        content_length = bytes.size();
        body = method == Method::head ? std::string() : std::move(bytes);
    }
};

// A response with a short text/plain body (errors, 404s), and one with a JSON body.
HttpResponse text_response(unsigned status, std::string_view text, Method method);
HttpResponse json_response(unsigned status, std::string json, Method method);

// Whether `header` (an If-None-Match or If-Match value: "*" or a list of entity-tags) matches
// `etag` (a quoted strong tag). Strong comparison (RFC 9110 section 8.8.3.2) rejects weak tags;
// weak comparison (for If-None-Match) compares the opaque parts only.
enum class TagComparison { strong, weak };
bool etag_list_matches(std::string_view header, std::string_view etag, TagComparison comparison);

}  // namespace pmc::cli::serve

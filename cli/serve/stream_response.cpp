#include "stream_response.hpp"

#include <string>

#include "byte_ranges.hpp"

namespace pmc::cli::serve {

namespace {

constexpr std::string_view k_stream_type = "application/octet-stream";

void add_representation_headers(HttpResponse& response, const std::string& etag) {
    response.add_header("ETag", etag);
    response.add_header("Cache-Control", "public, max-age=31536000, immutable");
    response.add_header("Accept-Ranges", "bytes");
}

std::string content_range(const ByteRange& range, std::uint64_t length) {
    return "bytes " + std::to_string(range.first) + "-" + std::to_string(range.last) + "/" +
           std::to_string(length);
}

// Appends the bytes of `range` to `out`.
Status append_range(const storage::StreamReader& reader, const ByteRange& range, std::string& out) {
    const std::size_t at = out.size();
    out.resize(at + range.size());
    return reader.read(range.first,
                       {reinterpret_cast<std::uint8_t*>(out.data()) + at, range.size()});
}

// multipart/byteranges (RFC 9110 section 14.6): one part per range, each with its own
// Content-Type and Content-Range.
Result<std::string> multipart_body(const storage::StreamReader& reader,
                                   const std::vector<ByteRange>& ranges,
                                   const std::string& boundary) {
    std::string body;
    for (const ByteRange& range : ranges) {
        body += "--" + boundary + "\r\nContent-Type: " + std::string(k_stream_type) +
                "\r\nContent-Range: " + content_range(range, reader.size()) + "\r\n\r\n";
        PMC_TRY(append_range(reader, range, body));
        body += "\r\n";
    }
    body += "--" + boundary + "--\r\n";
    return body;
}

// Whether the Range header applies (If-Range absent, or naming this representation).
bool range_applies(const HttpRequest& request, const std::string& etag) {
    if (request.method != Method::get || !request.range) {
        return false;
    }
    return !request.if_range || *request.if_range == etag;
}

Result<HttpResponse> ranged_response(const HttpRequest& request, const RangeRequest& ranges,
                                     const storage::StreamReader& reader, const std::string& etag,
                                     std::string_view content_hash) {
    HttpResponse response;
    add_representation_headers(response, etag);
    if (ranges.outcome == RangeOutcome::unsatisfiable) {
        response.status = 416;
        response.add_header("Content-Range", "bytes */" + std::to_string(reader.size()));
        return response;
    }
    response.status = 206;
    if (ranges.ranges.size() == 1) {
        response.add_header("Content-Type", std::string(k_stream_type));
        response.add_header("Content-Range", content_range(ranges.ranges[0], reader.size()));
        std::string body;
        PMC_TRY(append_range(reader, ranges.ranges[0], body));
        response.set_body(std::move(body), request.method);
        return response;
    }
    const std::string boundary = "pmc-" + std::string(content_hash);
    response.add_header("Content-Type", "multipart/byteranges; boundary=" + boundary);
    PMC_TRY_ASSIGN(std::string body, multipart_body(reader, ranges.ranges, boundary));
    response.set_body(std::move(body), request.method);
    return response;
}

}  // namespace

Result<HttpResponse> stream_response(const HttpRequest& request,
                                     const storage::StreamReader& reader,
                                     std::string_view content_hash) {
    const std::string etag = "\"" + std::string(content_hash) + "\"";
    if (request.if_match && !etag_list_matches(*request.if_match, etag, TagComparison::strong)) {
        HttpResponse failed = text_response(412, "precondition failed", request.method);
        failed.add_header("ETag", etag);
        return failed;
    }
    if (request.if_none_match &&
        etag_list_matches(*request.if_none_match, etag, TagComparison::weak)) {
        HttpResponse not_modified;
        not_modified.status = 304;
        add_representation_headers(not_modified, etag);
        return not_modified;
    }
    if (range_applies(request, etag)) {
        const RangeRequest ranges = parse_range_header(*request.range, reader.size());
        if (ranges.outcome != RangeOutcome::whole) {
            return ranged_response(request, ranges, reader, etag, content_hash);
        }
    }
    HttpResponse whole;
    add_representation_headers(whole, etag);
    whole.add_header("Content-Type", std::string(k_stream_type));
    if (request.method == Method::head) {
        whole.content_length = reader.size();
        return whole;
    }
    std::string body;
    if (reader.size() > 0) {
        PMC_TRY(append_range(reader, {0, reader.size() - 1}, body));
    }
    whole.set_body(std::move(body), request.method);
    return whole;
}

}  // namespace pmc::cli::serve

#pragma once
// The answer to GET or HEAD of one stored stream (RFC 9110): strong ETag from the stream's
// content hash (its store location), immutable caching (the bytes behind a location never
// change, so any cache or CDN may keep them for good), and byte ranges.
//
// Order of evaluation (RFC 9110 section 13.2.2): If-Match that does not match -> 412;
// If-None-Match that matches -> 304; then Range, for GET only (section 14.2: GET is the only
// method range handling is defined for, so HEAD answers as a GET without Range would), honoured
// only when If-Range is absent or names this ETag (an If-Range date never matches: the server
// sends no Last-Modified). See byte_ranges.hpp for 200 / 206 / 416.

#include <string_view>

#include "http_message.hpp"
#include "pmc/codec/status.hpp"
#include "pmc/storage/stream_store.hpp"

namespace pmc::cli::serve {

// `content_hash` is the location's hex stem (the ETag's opaque part). Errors are those of the
// reads (the file shrank under us: truncated_stream; io_error).
Result<HttpResponse> stream_response(const HttpRequest& request,
                                     const storage::StreamReader& reader,
                                     std::string_view content_hash);

}  // namespace pmc::cli::serve

#pragma once
// The request-target of an HTTP request (RFC 9110 section 7.1, origin-form only: "/path?query").
// Percent-decoding is strict: "%" must be followed by two hex digits, and a decoded NUL is an
// error, so a decoded name is always a plain string the catalog can look up.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"

namespace pmc::cli::serve {

struct RequestTarget {
    std::string path;   // as received, still percent-encoded
    std::string query;  // without the '?'; empty when none
};

// invalid_argument for a target that is not in origin-form (does not start with '/').
Result<RequestTarget> split_target(std::string_view target);

// "%2F" -> "/" and so on; invalid_argument for a bad escape or a NUL.
Result<std::string> percent_decode(std::string_view text);

// The value of `name` in "a=1&b=2" (percent-decoded); nullopt when absent.
Result<std::optional<std::string>> query_parameter(std::string_view query, std::string_view name);

}  // namespace pmc::cli::serve

#pragma once
// Turns a failed TextScanner read into a reader error at the scanner's line. Kept apart from the
// scanner so the scanner stays free of error types and message building.

#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"
#include "reader_error.hpp"
#include "text_scanner.hpp"

namespace pmc::io::detail {

// `context` names the element ("vertex 3", "face 12"); `what` the value ("coordinate z").
// A missing or malformed value is a parse_error; a number that does not fit is
// `range_code` (invalid_mesh for coordinates and indices, parse_error for header counts).
inline Error scan_error(Scan result, TextScanner& scanner, const std::string& name,
                        std::string_view context, std::string_view what,
                        ErrorCode range_code = ErrorCode::invalid_mesh) {
    std::string problem(context);
    if (!problem.empty())
        problem += ": ";
    problem += describe_bad_number(what, scanner.quote_token(), result == Scan::out_of_range);
    const ErrorCode code = result == Scan::out_of_range ? range_code : ErrorCode::parse_error;
    return line_error(code, name, scanner.line(), problem);
}

// "vertex 3: " + problem, at the scanner's line.
inline Error element_error(ErrorCode code, TextScanner& scanner, const std::string& name,
                           std::string_view context, std::string_view problem) {
    std::string text(context);
    text.append(": ").append(problem);
    return line_error(code, name, scanner.line(), text);
}

// The common "something follows where the line should end" error.
inline Error trailing_error(TextScanner& scanner, const std::string& name, std::string_view context,
                            std::string_view after) {
    std::string problem = "unexpected ";
    problem.append(scanner.quote_token()).append(" after ").append(after);
    return element_error(ErrorCode::parse_error, scanner, name, context, problem);
}

}  // namespace pmc::io::detail

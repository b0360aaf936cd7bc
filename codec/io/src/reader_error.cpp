#include "reader_error.hpp"

namespace pmc::io::detail {

namespace {

std::string prefixed(const std::string& name, std::string_view rest) {
    std::string message;
    message.reserve(name.size() + rest.size() + 2);
    if (!name.empty())
        message.append(name).append(": ");
    message.append(rest);
    return message;
}

}  // namespace

Error file_error(ErrorCode code, const std::string& name, std::string_view problem) {
    return make_error(code, prefixed(name, problem));
}

Error line_error(ErrorCode code, const std::string& name, std::uint64_t line,
                 std::string_view problem) {
    std::string rest = "line " + std::to_string(line) + ": ";
    rest.append(problem);
    return make_error(code, prefixed(name, rest));
}

Error record_error(ErrorCode code, const std::string& name, std::string_view element,
                   std::uint64_t index, std::string_view problem) {
    std::string rest(element);
    rest.append(" ").append(std::to_string(index)).append(" (binary body): ").append(problem);
    return make_error(code, prefixed(name, rest));
}

std::string describe_bad_number(std::string_view expected, std::string_view quoted_token,
                                bool out_of_range) {
    std::string text = out_of_range ? "value out of range for " : "expected ";
    text.append(expected).append(", found ").append(quoted_token);
    return text;
}

}  // namespace pmc::io::detail

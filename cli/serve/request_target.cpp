#include "request_target.hpp"

namespace pmc::cli::serve {

namespace {

int hex_value(char c) {
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

}  // namespace

Result<RequestTarget> split_target(std::string_view target) {
    if (target.empty() || target.front() != '/') {
        return make_error(ErrorCode::invalid_argument, "request target \"" +
                                                           std::string(target.substr(0, 200)) +
                                                           "\" is not an absolute path");
    }
    const std::size_t question = target.find('?');
    RequestTarget split;
    split.path = std::string(target.substr(0, question));
    if (question != std::string_view::npos) {
        split.query = std::string(target.substr(question + 1));
    }
    const std::size_t hash = split.query.find('#');
    if (hash != std::string::npos) {
        split.query.resize(hash);
    }
    return split;
}

Result<std::string> percent_decode(std::string_view text) {
    std::string decoded;
    decoded.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '%') {
            decoded += text[i];
            continue;
        }
        const int high = i + 2 < text.size() ? hex_value(text[i + 1]) : -1;
        const int low = i + 2 < text.size() ? hex_value(text[i + 2]) : -1;
        if (high < 0 || low < 0) {
            return make_error(ErrorCode::invalid_argument,
                              "bad percent-escape in \"" + std::string(text.substr(0, 200)) + "\"");
        }
        const char c = static_cast<char>(high * 16 + low);
        if (c == '\0') {
            return make_error(ErrorCode::invalid_argument, "a request path holds %00");
        }
        decoded += c;
        i += 2;
    }
    return decoded;
}

Result<std::optional<std::string>> query_parameter(std::string_view query, std::string_view name) {
    while (!query.empty()) {
        const std::size_t amp = query.find('&');
        const std::string_view pair = query.substr(0, amp);
        const std::size_t equals = pair.find('=');
        if (pair.substr(0, equals) == name) {
            const std::string_view raw =
                equals == std::string_view::npos ? std::string_view() : pair.substr(equals + 1);
            PMC_TRY_ASSIGN(std::string value, percent_decode(raw));
            return std::optional<std::string>(std::move(value));
        }
        if (amp == std::string_view::npos) {
            break;
        }
        query.remove_prefix(amp + 1);
    }
    return std::optional<std::string>();
}

}  // namespace pmc::cli::serve

#include "text_scanner.hpp"

namespace pmc::io::detail {

namespace {

// Past the line end at `pos` ("\n", "\r\n" or "\r"), which must be one.
const char* after_line_end(const char* pos, const char* end) {
    if (*pos == '\r') {
        ++pos;
        if (pos != end && *pos == '\n')
            ++pos;
        return pos;
    }
    return pos + 1;
}

}  // namespace

void TextScanner::next_line() {
    for (;;) {
        const char* start = m_pos;
        while (m_pos != m_end && *m_pos != '\n' && *m_pos != '\r')
            ++m_pos;
        if (m_pos == m_end)
            return;
        // A continued line goes on: the rest of a statement being skipped is skipped too.
        const bool continued = m_continuation && m_pos != start && m_pos[-1] == '\\';
        m_pos = after_line_end(m_pos, m_end);
        ++m_line;
        if (!continued)
            return;
    }
}

void TextScanner::skip_continuation() {
    ++m_pos;  // the backslash
    if (m_pos == m_end)
        return;
    m_pos = after_line_end(m_pos, m_end);
    ++m_line;
}

std::string_view TextScanner::read_rest_of_line() {
    skip_blanks();
    const char* start = m_pos;
    while (m_pos != m_end && *m_pos != '\n' && *m_pos != '\r' &&
           (m_comment == 0 || *m_pos != m_comment)) {
        ++m_pos;
    }
    const char* end = m_pos;
    while (end != start && (end[-1] == ' ' || end[-1] == '\t'))
        --end;
    return {start, static_cast<std::size_t>(end - start)};
}

std::string_view TextScanner::peek_token() {
    skip_blanks();
    const char* end = m_pos;
    while (!is_separator(end))
        ++end;
    return {m_pos, static_cast<std::size_t>(end - m_pos)};
}

std::string TextScanner::quote_token() {
    constexpr std::size_t k_max_quoted = 32;
    std::string_view token = peek_token();
    if (token.empty())
        return "end of line";
    std::string quoted = "'";
    for (const char c : token.substr(0, k_max_quoted)) {
        // Binary garbage must not end up raw in a log line.
        quoted += (c >= 0x20 && c < 0x7f) ? c : '?';
    }
    if (token.size() > k_max_quoted)
        quoted += "...";
    return quoted + "'";
}

}  // namespace pmc::io::detail

#include "text_scanner.hpp"

namespace pmc::io::detail {

void TextScanner::next_line() {
    while (m_pos != m_end && *m_pos != '\n' && *m_pos != '\r')
        ++m_pos;
    if (m_pos == m_end)
        return;
    if (*m_pos == '\r') {
        ++m_pos;
        if (m_pos != m_end && *m_pos == '\n')
            ++m_pos;
    } else {
        ++m_pos;
    }
    ++m_line;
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

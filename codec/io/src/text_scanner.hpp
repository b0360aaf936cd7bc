#pragma once
// A forward-only scanner over ASCII mesh text (OFF, OBJ, the body of an ASCII PLY). It works on
// lines because every format here is line-oriented and errors must name a line: tokens are
// separated by spaces or tabs, a line ends at "\n", "\r\n" or a lone "\r", and an optional
// comment character ends a line early. With LineContinuation::backslash (OBJ), a backslash right
// before a line end joins the next line to this one: it reads as a blank, and line() still
// counts the physical lines, so errors point where an editor shows them. Numbers go through
// std::from_chars (no locale, no iostreams); every number must end at a separator, so "1.5abc" or
// "0x10" is malformed rather than silently read as a prefix.
//
// The hot functions are inline: a 1M-face OBJ is ~40 MB of text, and the scanner is the loop.

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>

namespace pmc::io::detail {

enum class LineContinuation { none, backslash };

enum class Scan {
    ok,
    missing,       // the line ended before the value
    malformed,     // the token is not a number of the requested kind
    out_of_range,  // a number, but it does not fit the requested type
};

class TextScanner {
  public:
    // `comment` is the character that starts a comment running to the end of the line, or 0.
    // `first_line` is the number of the line `text` starts on (1 for a whole file).
    explicit TextScanner(std::string_view text, char comment = '#', std::uint64_t first_line = 1,
                         LineContinuation continuation = LineContinuation::none)
        : m_pos(text.data()),
          m_end(text.data() + text.size()),
          m_line(first_line),
          m_comment(comment),
          m_continuation(continuation == LineContinuation::backslash) {}

    bool at_end() const { return m_pos == m_end; }
    std::uint64_t line() const { return m_line; }
    std::size_t remaining_bytes() const { return static_cast<std::size_t>(m_end - m_pos); }

    void skip_blanks() {
        while (m_pos != m_end) {
            if (*m_pos == ' ' || *m_pos == '\t') {
                ++m_pos;
            } else if (*m_pos == '\\' && continues_line(m_pos)) {
                skip_continuation();
            } else {
                return;
            }
        }
    }

    // True when nothing but blanks (and perhaps a comment) is left on the current line.
    bool at_line_end() {
        skip_blanks();
        return m_pos == m_end || *m_pos == '\n' || *m_pos == '\r' ||
               (m_comment != 0 && *m_pos == m_comment);
    }

    // Moves to the start of the next line, discarding whatever is left on this one.
    void next_line();

    // Skips lines holding only blanks or comments. Returns false at the end of the text.
    bool skip_empty_lines() {
        while (at_line_end()) {
            if (m_pos == m_end)
                return false;
            next_line();
        }
        return true;
    }

    // The next token on this line (up to a blank, a line end or the comment character) without
    // consuming it; empty at the line end. For keywords and for quoting bad input in errors.
    std::string_view peek_token();
    std::string_view read_token() {
        const std::string_view token = peek_token();
        m_pos += token.size();
        return token;
    }

    // The next character, or 0 at the end of the text.
    char peek_char() const { return m_pos == m_end ? '\0' : *m_pos; }
    void advance() { ++m_pos; }

    Scan read_double(double& value) {
        if (at_line_end())
            return Scan::missing;
        const char* start = skip_plus();
        const auto [ptr, ec] = std::from_chars(start, m_end, value);
        return finish_number(ptr, ec);
    }

    template <typename Int>
    Scan read_integer(Int& value) {
        if (at_line_end())
            return Scan::missing;
        const char* start = skip_plus();
        const auto [ptr, ec] = std::from_chars(start, m_end, value);
        return finish_number(ptr, ec);
    }

    // Like read_integer, but the number may also end at '/' (OBJ "f 1/2/3").
    Scan read_index(std::int64_t& value) {
        if (at_line_end())
            return Scan::missing;
        const char* start = skip_plus();
        const auto [ptr, ec] = std::from_chars(start, m_end, value);
        if (ec == std::errc() && ptr != m_end && *ptr == '/') {
            m_pos = ptr;
            return Scan::ok;
        }
        return finish_number(ptr, ec);
    }

    // The rest of the line, up to its end or a comment, without the blanks around it (OBJ's
    // "usemtl red paint" gives "red paint"); the scanner is then at the line's end.
    std::string_view read_rest_of_line();

    // Quotes the token at the current position for an error message (shortened if long).
    std::string quote_token();

  private:
    // from_chars does not take a leading '+', which some writers emit.
    const char* skip_plus() const {
        if (*m_pos == '+' && m_pos + 1 != m_end && m_pos[1] != '-' && m_pos[1] != '+') {
            return m_pos + 1;
        }
        return m_pos;
    }

    bool is_separator(const char* p) const {
        return p == m_end || *p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' ||
               (m_comment != 0 && *p == m_comment) || (*p == '\\' && continues_line(p));
    }

    // A backslash at `p` that joins the next line (or ends the text).
    bool continues_line(const char* p) const {
        return m_continuation && (p + 1 == m_end || p[1] == '\n' || p[1] == '\r');
    }
    // Past the backslash and the line end that follows it.
    void skip_continuation();

    Scan finish_number(const char* ptr, std::errc ec) {
        if (ec == std::errc::invalid_argument || !is_separator(ptr))
            return Scan::malformed;
        if (ec == std::errc::result_out_of_range)
            return Scan::out_of_range;
        m_pos = ptr;
        return Scan::ok;
    }

    const char* m_pos;
    const char* m_end;
    std::uint64_t m_line;
    char m_comment;
    bool m_continuation;
};

}  // namespace pmc::io::detail

#include "json_reader.hpp"

#include <charconv>
#include <cstdlib>

namespace pmc::test {

namespace {

class Parser {
  public:
    explicit Parser(std::string_view text) : m_text(text) {}

    JsonParse parse() {
        JsonParse result;
        JsonValue value;
        skip_space();
        if (parse_value(value, 0)) {
            skip_space();
            if (m_pos == m_text.size()) {
                result.value = std::move(value);
                return result;
            }
            fail("text after the value");
        }
        result.error = m_error;
        return result;
    }

  private:
    static constexpr int k_max_depth = 64;

    bool fail(const std::string& what) {
        if (m_error.empty())
            m_error = what + " at byte " + std::to_string(m_pos);
        return false;
    }
    bool at_end() const { return m_pos >= m_text.size(); }
    char peek() const { return at_end() ? '\0' : m_text[m_pos]; }
    void skip_space() {
        while (!at_end() && (peek() == ' ' || peek() == '\n' || peek() == '\r' || peek() == '\t')) {
            ++m_pos;
        }
    }
    bool literal(std::string_view word) {
        if (m_text.substr(m_pos, word.size()) != word)
            return fail("bad literal");
        m_pos += word.size();
        return true;
    }

    bool parse_value(JsonValue& out, int depth) {
        if (depth > k_max_depth)
            return fail("nesting too deep");
        switch (peek()) {
            case '{':
                return parse_object(out, depth);
            case '[':
                return parse_array(out, depth);
            case '"': {
                std::string text;
                if (!parse_string(text))
                    return false;
                out.data = std::move(text);
                return true;
            }
            case 't':
                out.data = true;
                return literal("true");
            case 'f':
                out.data = false;
                return literal("false");
            case 'n':
                out.data = nullptr;
                return literal("null");
            default:
                return parse_number(out);
        }
    }

    bool parse_object(JsonValue& out, int depth) {
        JsonValue::Object object;
        ++m_pos;
        skip_space();
        if (peek() == '}') {
            ++m_pos;
            out.data = std::move(object);
            return true;
        }
        while (true) {
            skip_space();
            std::string key;
            if (peek() != '"')
                return fail("expected a key");
            if (!parse_string(key))
                return false;
            skip_space();
            if (peek() != ':')
                return fail("expected ':'");
            ++m_pos;
            skip_space();
            JsonValue value;
            if (!parse_value(value, depth + 1))
                return false;
            if (!object.emplace(key, std::move(value)).second)
                return fail("duplicate key " + key);
            skip_space();
            if (peek() == ',') {
                ++m_pos;
                continue;
            }
            if (peek() != '}')
                return fail("expected ',' or '}'");
            ++m_pos;
            out.data = std::move(object);
            return true;
        }
    }

    bool parse_array(JsonValue& out, int depth) {
        JsonValue::Array array;
        ++m_pos;
        skip_space();
        if (peek() == ']') {
            ++m_pos;
            out.data = std::move(array);
            return true;
        }
        while (true) {
            skip_space();
            JsonValue value;
            if (!parse_value(value, depth + 1))
                return false;
            array.push_back(std::move(value));
            skip_space();
            if (peek() == ',') {
                ++m_pos;
                continue;
            }
            if (peek() != ']')
                return fail("expected ',' or ']'");
            ++m_pos;
            out.data = std::move(array);
            return true;
        }
    }

    static void append_utf8(std::string& out, std::uint32_t code_point) {
        if (code_point < 0x80) {
            out += static_cast<char>(code_point);
        } else if (code_point < 0x800) {
            out += static_cast<char>(0xC0 | (code_point >> 6));
            out += static_cast<char>(0x80 | (code_point & 0x3F));
        } else if (code_point < 0x10000) {
            out += static_cast<char>(0xE0 | (code_point >> 12));
            out += static_cast<char>(0x80 | ((code_point >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code_point & 0x3F));
        } else {
            out += static_cast<char>(0xF0 | (code_point >> 18));
            out += static_cast<char>(0x80 | ((code_point >> 12) & 0x3F));
            out += static_cast<char>(0x80 | ((code_point >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code_point & 0x3F));
        }
    }

    bool parse_hex4(std::uint32_t& out) {
        if (m_pos + 4 > m_text.size())
            return fail("short \\u escape");
        const auto result =
            std::from_chars(m_text.data() + m_pos, m_text.data() + m_pos + 4, out, 16);
        if (result.ptr != m_text.data() + m_pos + 4)
            return fail("bad \\u escape");
        m_pos += 4;
        return true;
    }

    bool parse_escape(std::string& out) {
        const char c = peek();
        ++m_pos;
        switch (c) {
            case '"':
            case '\\':
            case '/':
                out += c;
                return true;
            case 'b':
                out += '\b';
                return true;
            case 'f':
                out += '\f';
                return true;
            case 'n':
                out += '\n';
                return true;
            case 'r':
                out += '\r';
                return true;
            case 't':
                out += '\t';
                return true;
            case 'u': {
                std::uint32_t code_point = 0;
                if (!parse_hex4(code_point))
                    return false;
                if (code_point >= 0xD800 && code_point <= 0xDBFF) {
                    std::uint32_t low = 0;
                    if (!literal("\\u") || !parse_hex4(low))
                        return false;
                    if (low < 0xDC00 || low > 0xDFFF)
                        return fail("bad surrogate pair");
                    code_point = 0x10000 + ((code_point - 0xD800) << 10) + (low - 0xDC00);
                } else if (code_point >= 0xDC00 && code_point <= 0xDFFF) {
                    return fail("lone low surrogate");
                }
                append_utf8(out, code_point);
                return true;
            }
            default:
                return fail("bad escape");
        }
    }

    bool parse_string(std::string& out) {
        ++m_pos;  // the opening quote
        while (true) {
            if (at_end())
                return fail("unterminated string");
            const auto c = static_cast<unsigned char>(peek());
            if (c == '"') {
                ++m_pos;
                return true;
            }
            if (c < 0x20)
                return fail("raw control character in a string");
            ++m_pos;
            if (c == '\\') {
                if (!parse_escape(out))
                    return false;
            } else {
                out += static_cast<char>(c);
            }
        }
    }

    bool digits() {
        const std::size_t start = m_pos;
        while (peek() >= '0' && peek() <= '9')
            ++m_pos;
        return m_pos > start;
    }

    // number = [ "-" ] ( "0" / digit1-9 *digit ) [ "." 1*digit ] [ ( "e" / "E" ) [ "+" / "-" ]
    // 1*digit ]
    bool parse_number(JsonValue& out) {
        const std::size_t start = m_pos;
        if (peek() == '-')
            ++m_pos;
        if (peek() == '0') {
            ++m_pos;
        } else if (!digits()) {
            return fail("expected a value");
        }
        if (peek() == '.') {
            ++m_pos;
            if (!digits())
                return fail("expected digits after '.'");
        }
        if (peek() == 'e' || peek() == 'E') {
            ++m_pos;
            if (peek() == '+' || peek() == '-')
                ++m_pos;
            if (!digits())
                return fail("expected exponent digits");
        }
        out.number_text = std::string(m_text.substr(start, m_pos - start));
        out.data = std::strtod(out.number_text.c_str(), nullptr);
        return true;
    }

    std::string_view m_text;
    std::size_t m_pos = 0;
    std::string m_error;
};

}  // namespace

JsonParse parse_json(std::string_view text) {
    return Parser(text).parse();
}

}  // namespace pmc::test

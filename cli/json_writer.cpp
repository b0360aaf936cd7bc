#include "json_writer.hpp"

#include <array>
#include <cassert>
#include <charconv>
#include <cmath>
#include <sstream>

namespace pmc::cli {

namespace {

// Length of the valid UTF-8 sequence at the start of `text`, or 0 when it is not one
// (overlong forms, surrogates and code points above U+10FFFF are invalid).
std::size_t utf8_sequence_length(std::string_view text) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(0);
    std::size_t length = 0;
    std::uint32_t code_point = 0;
    if (lead < 0x80)
        return 1;
    if (lead >= 0xC2 && lead <= 0xDF) {
        length = 2;
        code_point = lead & 0x1Fu;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
        length = 3;
        code_point = lead & 0x0Fu;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
        length = 4;
        code_point = lead & 0x07u;
    } else {
        return 0;
    }
    if (text.size() < length)
        return 0;
    for (std::size_t k = 1; k < length; ++k) {
        if ((byte(k) & 0xC0u) != 0x80u)
            return 0;
        code_point = (code_point << 6) | (byte(k) & 0x3Fu);
    }
    constexpr std::array<std::uint32_t, 5> k_smallest = {0, 0, 0x80, 0x800, 0x10000};
    if (code_point < k_smallest[length] || code_point > 0x10FFFF)
        return 0;
    if (code_point >= 0xD800 && code_point <= 0xDFFF)
        return 0;
    return length;
}

void write_escaped(std::ostream& out, std::string_view text) {
    constexpr char k_hex[] = "0123456789abcdef";
    std::size_t k = 0;
    while (k < text.size()) {
        const auto c = static_cast<unsigned char>(text[k]);
        switch (c) {
            case '"':
                out << "\\\"";
                break;
            case '\\':
                out << "\\\\";
                break;
            case '\b':
                out << "\\b";
                break;
            case '\f':
                out << "\\f";
                break;
            case '\n':
                out << "\\n";
                break;
            case '\r':
                out << "\\r";
                break;
            case '\t':
                out << "\\t";
                break;
            default:
                if (c < 0x20) {
                    out << "\\u00" << k_hex[c >> 4] << k_hex[c & 0xF];
                } else if (c >= 0x80) {
                    const std::size_t length = utf8_sequence_length(text.substr(k));
                    if (length == 0) {
                        out << "\\ufffd";
                    } else {
                        out << text.substr(k, length);
                        k += length - 1;
                    }
                } else {
                    out << static_cast<char>(c);
                }
                break;
        }
        ++k;
    }
}

}  // namespace

JsonWriter::JsonWriter(std::ostream& out, JsonStyle style) : m_out(out), m_style(style) {}

void JsonWriter::newline() {
    if (m_style == JsonStyle::compact)
        return;
    m_out << '\n';
    for (std::size_t k = 0; k < m_stack.size(); ++k)
        m_out << "  ";
}

void JsonWriter::before_value() {
    if (m_stack.empty()) {
        assert(!m_wrote_top_level && "a JSON document holds one top-level value");
        m_wrote_top_level = true;
        return;
    }
    Level& level = m_stack.back();
    if (level.scope == Scope::object) {
        assert(m_key_pending && "a value inside an object needs a key first");
        m_key_pending = false;
        return;
    }
    if (!level.empty)
        m_out << ',';
    level.empty = false;
    newline();
}

void JsonWriter::key(std::string_view name) {
    assert(!m_stack.empty() && m_stack.back().scope == Scope::object && !m_key_pending);
    Level& level = m_stack.back();
    if (!level.empty)
        m_out << ',';
    level.empty = false;
    newline();
    write_escaped(m_out << '"', name);
    m_out << (m_style == JsonStyle::compact ? "\":" : "\": ");
    m_key_pending = true;
}

void JsonWriter::begin(Scope scope, char bracket) {
    before_value();
    m_out << bracket;
    m_stack.push_back({scope});
}

void JsonWriter::end([[maybe_unused]] Scope scope, char bracket) {
    assert(!m_stack.empty() && m_stack.back().scope == scope && !m_key_pending);
    const bool empty = m_stack.back().empty;
    m_stack.pop_back();
    if (!empty)
        newline();
    m_out << bracket;
    if (m_stack.empty() && m_style == JsonStyle::indented)
        m_out << '\n';
}

void JsonWriter::begin_object() {
    begin(Scope::object, '{');
}
void JsonWriter::end_object() {
    end(Scope::object, '}');
}
void JsonWriter::begin_array() {
    begin(Scope::array, '[');
}
void JsonWriter::end_array() {
    end(Scope::array, ']');
}

void JsonWriter::write_string(std::string_view text) {
    m_out << '"';
    write_escaped(m_out, text);
    m_out << '"';
}

void JsonWriter::value(std::string_view text) {
    before_value();
    write_string(text);
}

void JsonWriter::value(bool flag) {
    before_value();
    m_out << (flag ? "true" : "false");
}

void JsonWriter::value(double number) {
    before_value();
    if (!std::isfinite(number)) {
        m_out << "null";
        return;
    }
    std::array<char, 32> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), number);
    assert(result.ec == std::errc());
    m_out << std::string_view(buffer.data(), static_cast<std::size_t>(result.ptr - buffer.data()));
}

void JsonWriter::value(std::int64_t number) {
    before_value();
    m_out << number;
}

void JsonWriter::value(std::uint64_t number) {
    before_value();
    m_out << number;
}

void JsonWriter::null() {
    before_value();
    m_out << "null";
}

std::string json_quote(std::string_view text) {
    std::ostringstream out;
    out << '"';
    write_escaped(out, text);
    out << '"';
    return out.str();
}

}  // namespace pmc::cli

#include "pmc/io/printable.hpp"

#include <cstdint>

namespace pmc::io {

namespace {

// Length of the valid UTF-8 sequence starting at text[at] (1..4), or 0 when the byte there does
// not start one. Overlong forms, surrogates and values past U+10FFFF are invalid.
std::size_t utf8_length(std::string_view text, std::size_t at) {
    const auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(text[at + i]); };
    const std::uint8_t lead = byte(0);
    if (lead < 0x80)
        return 1;
    std::size_t length = 0;
    std::uint32_t value = 0;
    if ((lead & 0xe0) == 0xc0) {
        length = 2;
        value = lead & 0x1f;
    } else if ((lead & 0xf0) == 0xe0) {
        length = 3;
        value = lead & 0x0f;
    } else if ((lead & 0xf8) == 0xf0) {
        length = 4;
        value = lead & 0x07;
    } else {
        return 0;
    }
    if (at + length > text.size())
        return 0;
    for (std::size_t i = 1; i < length; ++i) {
        if ((byte(i) & 0xc0) != 0x80)
            return 0;
        value = (value << 6) | (byte(i) & 0x3f);
    }
    constexpr std::uint32_t k_smallest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (value < k_smallest[length] || value > 0x10ffff || (value >= 0xd800 && value <= 0xdfff))
        return 0;
    return length;
}

// A character printable() must escape: C0 and DEL, or the C1 controls U+0080..U+009F (in UTF-8,
// 0xc2 followed by 0x80..0x9f).
bool is_control(std::string_view text, std::size_t at, std::size_t length) {
    const auto lead = static_cast<std::uint8_t>(text[at]);
    if (length == 1)
        return lead < 0x20 || lead == 0x7f;
    return length == 2 && lead == 0xc2 && static_cast<std::uint8_t>(text[at + 1]) < 0xa0;
}

void append_escaped_byte(std::string& out, char c) {
    static constexpr char k_hex[] = "0123456789abcdef";
    const auto byte = static_cast<std::uint8_t>(c);
    switch (c) {
        case '\n':
            out += "\\n";
            return;
        case '\t':
            out += "\\t";
            return;
        case '\r':
            out += "\\r";
            return;
        default:
            out += "\\x";
            out += k_hex[byte >> 4];
            out += k_hex[byte & 0xf];
    }
}

}  // namespace

std::string printable(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t at = 0; at < text.size();) {
        const std::size_t length = utf8_length(text, at);
        if (length == 0 || is_control(text, at, length)) {
            const std::size_t bad = length == 0 ? 1 : length;
            for (std::size_t i = 0; i < bad; ++i)
                append_escaped_byte(out, text[at + i]);
            at += bad;
        } else if (text[at] == '\\') {
            out += "\\\\";
            ++at;
        } else {
            out.append(text.substr(at, length));
            at += length;
        }
    }
    return out;
}

std::string quoted(std::string_view text) {
    // Built by appending: GCC 12 misreports `"'" + std::string&&` under -Wrestrict.
    std::string out = "'";
    out += text;
    out += "'";
    return out;
}

bool has_control_characters(std::string_view text) {
    for (std::size_t at = 0; at < text.size();) {
        const std::size_t length = utf8_length(text, at);
        if (length == 0 || is_control(text, at, length))
            return true;
        at += length;
    }
    return false;
}

}  // namespace pmc::io

#include "pmc/io/byte_size.hpp"

#include <string>

namespace pmc::io {

namespace {

Error size_error(std::string_view text, const std::string& problem) {
    return make_error(ErrorCode::invalid_argument,
                      "invalid size '" + std::string(text) + "': " + problem);
}

// The multiplier of a unit suffix ("" included), or 0 when it is not one.
std::uint64_t unit_multiplier(std::string_view unit) {
    if (!unit.empty() && unit.back() == 'B')
        unit.remove_suffix(1);
    if (unit.empty())
        return 1;
    std::uint64_t decimal = 0;
    int binary_shift = 0;
    switch (unit[0]) {
        case 'k':
        case 'K':
            decimal = 1000;
            binary_shift = 10;
            break;
        case 'M':
            decimal = 1000 * 1000;
            binary_shift = 20;
            break;
        case 'G':
            decimal = 1000 * 1000 * 1000;
            binary_shift = 30;
            break;
        default:
            return 0;
    }
    if (unit.size() == 1)
        return decimal;
    if (unit.size() == 2 && unit[1] == 'i')
        return std::uint64_t{1} << binary_shift;
    return 0;
}

}  // namespace

Result<std::uint64_t> parse_byte_size(std::string_view text) {
    if (text.empty())
        return size_error(text, "empty");
    if (text[0] == '-')
        return size_error(text, "sizes cannot be negative");
    std::size_t digits = 0;
    std::uint64_t value = 0;
    bool overflow = false;
    while (digits < text.size() && text[digits] >= '0' && text[digits] <= '9') {
        const auto digit = static_cast<std::uint64_t>(text[digits] - '0');
        if (value > (UINT64_MAX - digit) / 10)
            overflow = true;
        value = value * 10 + digit;
        ++digits;
    }
    if (digits == 0)
        return size_error(text, "expected a number of bytes such as 4096, 50k or 2Mi");
    const std::string_view unit = text.substr(digits);
    const std::uint64_t multiplier = unit_multiplier(unit);
    if (multiplier == 0) {
        return size_error(text, "unknown unit '" + std::string(unit) +
                                    "' (use k, Ki, M, Mi, G or Gi, optionally followed by B)");
    }
    if (overflow || value > UINT64_MAX / multiplier) {
        return size_error(text, "too large (the limit is 2^64 - 1 bytes)");
    }
    return value * multiplier;
}

}  // namespace pmc::io

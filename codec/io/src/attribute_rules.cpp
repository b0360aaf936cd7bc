#include "attribute_rules.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "number_format.hpp"
#include "ply_header.hpp"

namespace pmc::io::detail {

std::optional<AttributeMeaning> meaning_from_name(std::string_view word) {
    for (const AttributeMeaning meaning :
         {AttributeMeaning::colour, AttributeMeaning::normal, AttributeMeaning::texcoord,
          AttributeMeaning::label, AttributeMeaning::scalar}) {
        if (word == meaning_name(meaning))
            return meaning;
    }
    return std::nullopt;
}

bool is_integer_type(ScalarType type) {
    return ply_type_is_integer(ply_type_of(type));
}

const char* scalar_type_name(ScalarType type) {
    return ply_type_name(ply_type_of(type));
}

double held_value(double value, ScalarType type) {
    if (type != ScalarType::f32 || !std::isfinite(value))
        return value;
    if (std::abs(value) > static_cast<double>(std::numeric_limits<float>::max()))
        return std::copysign(std::numeric_limits<double>::infinity(), value);
    return static_cast<double>(static_cast<float>(value));
}

std::string value_problem(std::string_view what, double value) {
    if (std::isnan(value))
        return std::string(what) + " is NaN";
    if (std::isinf(value))
        return std::string(what) + " is infinite";
    return {};
}

void append_value(std::string& out, double value, ScalarType type) {
    if (is_integer_type(type)) {
        const auto integer = static_cast<std::int64_t>(value);
        if (integer < 0)
            out += '-';
        append_uint(out, integer < 0 ? static_cast<std::uint64_t>(-(integer + 1)) + 1
                                     : static_cast<std::uint64_t>(integer));
        return;
    }
    if (type == ScalarType::f32) {
        char buffer[32];
        const auto result =
            std::to_chars(buffer, buffer + sizeof buffer, static_cast<float>(value));
        out.append(buffer, result.ptr);
        return;
    }
    append_double(out, value);
}

bool all_bytes(const std::vector<double>& values) {
    for (const double value : values) {
        if (!(value >= 0.0 && value <= 255.0) || value != std::floor(value))
            return false;
    }
    return true;
}

}  // namespace pmc::io::detail

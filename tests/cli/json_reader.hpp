#pragma once
// A small strict JSON parser for the tests: it checks that `--json` output is valid JSON
// (RFC 8259) and lets the tests read fields out of it.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace pmc::test {

struct JsonValue {
    using Array = std::vector<JsonValue>;
    using Object = std::map<std::string, JsonValue>;
    std::variant<std::nullptr_t, bool, double, std::string, Array, Object> data;
    std::string number_text;  // a number as written, for exact integer checks

    bool is_null() const { return std::holds_alternative<std::nullptr_t>(data); }
    bool is_number() const { return std::holds_alternative<double>(data); }
    bool as_bool() const { return std::get<bool>(data); }
    double as_double() const { return std::get<double>(data); }
    std::uint64_t as_uint() const { return std::stoull(number_text); }
    const std::string& as_string() const { return std::get<std::string>(data); }
    const Array& as_array() const { return std::get<Array>(data); }
    const Object& as_object() const { return std::get<Object>(data); }
    bool has(const std::string& key) const { return as_object().count(key) > 0; }
    const JsonValue& operator[](const std::string& key) const { return as_object().at(key); }
    const JsonValue& operator[](std::size_t index) const { return as_array().at(index); }
};

struct JsonParse {
    std::optional<JsonValue> value;  // empty on error
    std::string error;               // what went wrong, and at which byte
};

// Parses exactly one JSON value (surrounding whitespace allowed).
JsonParse parse_json(std::string_view text);

}  // namespace pmc::test

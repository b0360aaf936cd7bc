#pragma once
// The rules every reader and writer applies to attribute values (mesh.hpp's MeshAttribute):
// values are finite (a NaN colour is refused like a NaN coordinate, naming the element), f32
// values are held as the float the file means (an ASCII "0.1" declared float is the float
// nearest 0.1, so a value reads back the same whichever encoding wrote it), and values are
// written in the shortest text that reads back to the same value of their type.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pmc/codec/attribute_names.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::io::detail {

bool is_integer_type(ScalarType type);
// The enums' words (pmc/codec/attribute_names.hpp), also those of PLY's pmc-corner comments.
using codec::meaning_name;
using codec::scope_name;
std::optional<AttributeMeaning> meaning_from_name(std::string_view name);
const char* scalar_type_name(ScalarType type);  // PLY's classic names: "uchar", "float", ...

// The value a file's number becomes when held as `type`: floats rounded to float for f32
// (infinite when out of float's range, which the finite check then refuses).
double held_value(double value, ScalarType type);

// "colour red is NaN", "texture coordinate v is infinite", or empty when `value` is finite.
std::string value_problem(std::string_view what, double value);

// Appends `value` as text: integers as integers, f32 in float's shortest round-trip form, f64
// in double's.
void append_value(std::string& out, double value, ScalarType type);

// Whether every value of the attribute is an integer in 0..255 (OFF colours are u8 then).
bool all_bytes(const std::vector<double>& values);

}  // namespace pmc::io::detail

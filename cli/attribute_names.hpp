#pragma once
// How pmc info and pmc bench name the attribute model's enums (pmc/codec/mesh.hpp, codec.hpp):
// one word each, the same in text and JSON.

#include "pmc/codec/codec.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::cli {

const char* meaning_name(AttributeMeaning meaning);      // "colour", "normal", ...
const char* scope_name(AttributeScope scope);            // "vertex", "face", "corner"
const char* scalar_type_name(ScalarType type);           // "i8", "u8", ... "f64"
const char* coding_name(codec::AttributeCoding coding);  // "integer", "quantized", ...

}  // namespace pmc::cli

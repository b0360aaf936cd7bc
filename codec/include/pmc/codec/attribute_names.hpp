#pragma once
// The one word that names each value of the attribute model's enums (pmc/codec/mesh.hpp,
// codec.hpp), as pmc info, pmc bench (text and JSON) and the files' own comments write them.

#include "pmc/codec/codec.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::codec {

const char* meaning_name(AttributeMeaning meaning);  // "colour", "normal", ...
const char* scope_name(AttributeScope scope);        // "vertex", "face", "corner"
const char* scalar_type_name(ScalarType type);       // "i8", "u8", ... "f64"
const char* coding_name(AttributeCoding coding);     // "integer", "quantized", ...

}  // namespace pmc::codec

#include "pmc/codec/attribute_names.hpp"

namespace pmc::codec {

const char* meaning_name(AttributeMeaning meaning) {
    switch (meaning) {
        case AttributeMeaning::colour:
            return "colour";
        case AttributeMeaning::normal:
            return "normal";
        case AttributeMeaning::texcoord:
            return "texcoord";
        case AttributeMeaning::label:
            return "label";
        case AttributeMeaning::scalar:
            return "scalar";
    }
    return "unknown";
}

const char* scope_name(AttributeScope scope) {
    switch (scope) {
        case AttributeScope::vertex:
            return "vertex";
        case AttributeScope::face:
            return "face";
        case AttributeScope::corner:
            return "corner";
    }
    return "unknown";
}

const char* scalar_type_name(ScalarType type) {
    switch (type) {
        case ScalarType::i8:
            return "i8";
        case ScalarType::u8:
            return "u8";
        case ScalarType::i16:
            return "i16";
        case ScalarType::u16:
            return "u16";
        case ScalarType::i32:
            return "i32";
        case ScalarType::u32:
            return "u32";
        case ScalarType::f32:
            return "f32";
        case ScalarType::f64:
            return "f64";
    }
    return "unknown";
}

const char* coding_name(AttributeCoding coding) {
    switch (coding) {
        case AttributeCoding::integer:
            return "integer";
        case AttributeCoding::quantized:
            return "quantized";
        case AttributeCoding::octahedral:
            return "octahedral";
        case AttributeCoding::exact:
            return "exact";
    }
    return "unknown";
}

}  // namespace pmc::codec

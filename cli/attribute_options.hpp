#pragma once
// The attribute precision flags that pmc encode, pmc add and pmc bench share
// (--attribute-bits, --normal-bits, --exact-attributes), and how they set the codec's options.

#include "pmc/codec/codec.hpp"

namespace CLI {
class App;
}

namespace pmc::cli {

struct AttributePrecision {
    int attribute_bits = codec::k_default_attribute_bits;
    int normal_bits = codec::k_default_normal_bits;
    bool exact = false;  // --exact-attributes: float attributes bit for bit
};

// Adds the three flags to `command`, writing into `precision` (which must outlive parsing).
void add_attribute_options(CLI::App& command, AttributePrecision& precision);

void apply_attribute_precision(const AttributePrecision& precision, codec::EncodeOptions& options);

}  // namespace pmc::cli

#include "attribute_options.hpp"

#include <CLI/CLI.hpp>

namespace pmc::cli {

void add_attribute_options(CLI::App& command, AttributePrecision& precision) {
    const CLI::Range bits(codec::k_min_attribute_bits, codec::k_max_attribute_bits);
    command
        .add_option("--attribute-bits", precision.attribute_bits,
                    "Grid bits of float texture coordinates, colours and properties (over each "
                    "component's range)")
        ->check(bits)
        ->capture_default_str();
    command
        .add_option("--normal-bits", precision.normal_bits,
                    "Bits per octahedral axis of unit normals (10: within 0.2 degrees)")
        ->check(bits)
        ->capture_default_str();
    command.add_flag("--exact-attributes", precision.exact,
                     "Keep float attributes bit for bit instead of on their grids");
}

void apply_attribute_precision(const AttributePrecision& precision, codec::EncodeOptions& options) {
    options.attribute_bits = precision.attribute_bits;
    options.normal_bits = precision.normal_bits;
    options.exact_attributes = precision.exact;
}

}  // namespace pmc::cli

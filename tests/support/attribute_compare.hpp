#pragma once
// Attributes of a decoded full LOD against the input's (GoogleTest assertions shared by the codec
// and storage tests).

#include <gtest/gtest.h>

#include <cstdint>
#include <span>

#include "pmc/codec/codec.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::test {

// Every vertex, face and corner value of `decoded` (vertex v is input vertex vertex_order[v]) is
// the input's: exactly for integer and exact codings, within half a grid step for quantized ones,
// within a quarter of a degree per component for octahedral normals (`infos`: the stream's
// attributes). Faces are matched by their vertices in any order and rotation, repeated faces by
// their values. Kinds, names, labels and metadata lines must be equal.
::testing::AssertionResult same_attributes(const Mesh& input, const Mesh& decoded,
                                           std::span<const std::uint32_t> vertex_order,
                                           std::span<const codec::AttributeInfo> infos);

}  // namespace pmc::test

#pragma once
// Bit-exact coordinates (issue #16): the bytes that take the positions the decoder rebuilds
// from the grid (quantize.hpp: Grid::position of each vertex's cell) back to the input's
// exact doubles, bit for bit (negative zero and subnormals included). The grid positions are
// the prediction; what is coded is how far the exact value lies from it, in the unit the
// input's numbers were written in:
//
//   float32             every coordinate is a float32 (binary PLY, most exporters): the
//                       difference of ordered float32 bit patterns between the value and
//                       float(prediction);
//   float64             any finite doubles: the same with ordered double patterns;
//   fixed_decimals      text written with D decimals (%f): the value is the double nearest
//                       k * 10^-D, and k - round(prediction * 10^D) is coded;
//   significant_digits  text written with P significant digits (%g): the same with the
//                       exponent e = floor(log10 |prediction|) - (P - 1).
//
// In the two decimal codings a value may sit at a finer exponent than predicted (a %g value
// just below a power of ten, a value written with more decimals than the rest): the shift
// is coded, nearly free when it is always 0. A value no decimal of the coding's form
// reaches exactly (an arbitrary double among text values) is escaped and coded as in
// float64. So every coding is lossless for every finite input, however far the exact value
// lies from its prediction (clamped boxes, overflowed nodes), only larger there.
//
//   exact_positions := coding:u8 [parameter:u8] range_coded_payload
//   parameter       := D in [0, 22] (fixed_decimals) | P in [1, 15] (significant_digits)
//   payload         := coordinate{3 * vertex_count}  (x, y, z of each vertex; models per axis)
//   coordinate      := pattern                         (float32, float64)
//                    | escaped:bit (escaped ? pattern : decimal)
//   decimal         := exponent_shift:sint count:wide [negative_zero:bit]  (bit when k == 0)
//   wide            := high:uint (high == 0 ? low:uint : low:raw32) [negative:bit]
//
// The decoder uses integer arithmetic and single IEEE operations only: a decimal value is
// k / 10^-e or k * 10^e with |k| <= 2^53 and |e| <= 22, both operands exact, so the one
// correctly rounded operation gives the nearest double (the exact decimal conversion for
// these k and e); the predictions are IEEE products of exact powers of ten. The same bits on
// every platform, with no library's number conversion involved.

#include <cstdint>
#include <span>
#include <vector>

#include "byte_io.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::codec {

enum class ExactCoding : std::uint8_t {
    automatic = 0,  // encoder only: the smallest of the codings that apply
    float32 = 1,
    float64 = 2,
    fixed_decimals = 3,
    significant_digits = 4,
};

// Appends the exact-position bytes for `exact` (the input's coordinates, finite, in the
// decoder's vertex order) given `predicted` (what the decoder reconstructs for each vertex,
// same order and count, finite). `automatic` codes every coding that applies and keeps the
// smallest. Errors (invalid_argument, nothing appended): sizes that differ, a non-finite
// value, float32 asked for while a coordinate is not a float32.
Status encode_exact_positions(std::span<const Vec3d> exact, std::span<const Vec3d> predicted,
                              ExactCoding coding, ByteWriter& out);

// The exact coordinates, one per predicted position. Safe on hostile bytes: it reads only
// `bytes`, decodes exactly predicted.size() vertices (its allocation is that, whatever the
// bytes say) and returns corrupt_stream for an unknown coding or parameter, a payload that
// runs out, or a symbol that gives a non-finite or out-of-range value; any other bytes give
// finite coordinates. Trailing bytes are not checked (the range coder's tail is implicit).
Result<std::vector<Vec3d>> decode_exact_positions(std::span<const std::uint8_t> bytes,
                                                  std::span<const Vec3d> predicted);

}  // namespace pmc::codec

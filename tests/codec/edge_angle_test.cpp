// The edge symbols' angle context (format 12, lod_chunk.hpp): the angle a patch edge
// subtends at its centre, in eighths of a half turn. Decoders on every platform must agree on
// it, so it must depend on the angle alone (not on scale or on where the patch is) and must
// stay exact for the largest coordinates a stream may hold.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "lod_chunk.hpp"

namespace pmc::codec {
namespace {

// The context of an edge whose ends lie at `degrees` either side of the x axis, `radius` from
// a centre at `offset`.
int context_at(double degrees, double radius, const IVec3& offset) {
    const double half = degrees * 3.14159265358979323846 / 360.0;
    const auto end = [&](double sign) {
        return IVec3{
            offset[0] + static_cast<std::int32_t>(std::lround(radius * std::cos(half))),
            offset[1] + static_cast<std::int32_t>(std::lround(sign * radius * std::sin(half))),
            offset[2]};
    };
    const DVec3 centre{static_cast<double>(offset[0]), static_cast<double>(offset[1]),
                       static_cast<double>(offset[2])};
    return edge_angle_context(end(1), end(-1), centre);
}

TEST(EdgeAngleContext, EachEighthOfAHalfTurnHasItsContext) {
    for (int k = 0; k < k_edge_angle_contexts; ++k) {
        const double middle = 22.5 * k + 11.25;
        EXPECT_EQ(context_at(middle, 1e6, {0, 0, 0}), k) << middle << " degrees";
    }
    // A triangle of a regular fan subtends 60 degrees at its centre; the corner a re-edged
    // hexagon leaves, 120.
    EXPECT_EQ(context_at(60, 1000, {0, 0, 0}), 2);
    EXPECT_EQ(context_at(120, 1000, {0, 0, 0}), 5);
}

TEST(EdgeAngleContext, DependsOnTheAngleAloneAtAnyScaleAndPlace) {
    const IVec3 places[] = {{0, 0, 0}, {-123456, 98765, 4321}, {1 << 27, -(1 << 27), 1 << 27}};
    for (const double degrees : {5.0, 40.0, 75.0, 100.0, 140.0, 170.0}) {
        const int expected = context_at(degrees, 1e6, {0, 0, 0});
        for (const double radius : {200.0, 1e4, 1e8}) {
            for (const IVec3& place : places) {
                EXPECT_EQ(context_at(degrees, radius, place), expected)
                    << degrees << " degrees, radius " << radius;
            }
        }
    }
}

TEST(EdgeAngleContext, ACentreOnAnEndOrBetweenThemIsDecided) {
    const IVec3 a{10, 0, 0}, b{-10, 0, 0};
    EXPECT_EQ(edge_angle_context(a, b, {10, 0, 0}), 0);                         // on an end
    EXPECT_EQ(edge_angle_context(a, b, {0, 0, 0}), k_edge_angle_contexts - 1);  // on the edge
    EXPECT_EQ(edge_angle_context(a, a, {0, 5, 0}), 0);  // a zero-length edge
    // The ends' order does not matter.
    const IVec3 c{3, 7, -2}, d{-5, 1, 9};
    const DVec3 centre{0.5, -1.25, 0.75};
    EXPECT_EQ(edge_angle_context(c, d, centre), edge_angle_context(d, c, centre));
}

}  // namespace
}  // namespace pmc::codec

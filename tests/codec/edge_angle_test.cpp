// The edge symbols' geometric contexts (format 12, lod_chunk.hpp): the angle a patch edge
// subtends at its centre, in eighths of a half turn, and the sum of the angles the face
// across has at the edge's ends, in sixths of a full turn. Decoders on every platform must
// agree on them, so they must depend on the angles alone (not on scale or on where the patch
// is) and must stay exact for the largest coordinates a stream may hold.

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

// The ends context of edge a-b (a at the origin, b on the x axis) whose face across has the
// angle `at_a` at a and `at_b` at b (degrees), its other corners `length` away.
int ends_context_at(double at_a, double at_b, double length, const IVec3& offset) {
    const double radians = 3.14159265358979323846 / 180.0;
    const auto point = [&](double x, double y) {
        return IVec3{offset[0] + static_cast<std::int32_t>(std::lround(x)),
                     offset[1] + static_cast<std::int32_t>(std::lround(y)), offset[2]};
    };
    const IVec3 a = point(0, 0), b = point(length, 0);
    const IVec3 after_a =
        point(length * std::cos(at_a * radians), -length * std::sin(at_a * radians));
    const IVec3 before_b =
        point(length - length * std::cos(at_b * radians), -length * std::sin(at_b * radians));
    return edge_ends_context(a, b, after_a, before_b);
}

TEST(EdgeEndsContext, EachSixthOfAFullTurnHasItsContext) {
    // Sums of 30, 80, 160, 200, 270 and 340 degrees, split unevenly between the ends.
    const double angles[6][2] = {{20, 10}, {50, 30}, {100, 60}, {110, 90}, {150, 120}, {170, 170}};
    for (int k = 0; k < 6; ++k) {
        EXPECT_EQ(ends_context_at(angles[k][0], angles[k][1], 1e5, {0, 0, 0}), k)
            << angles[k][0] << " + " << angles[k][1] << " degrees";
        EXPECT_EQ(ends_context_at(angles[k][1], angles[k][0], 1e5, {0, 0, 0}), k) << "ends swapped";
    }
}

TEST(EdgeEndsContext, DependsOnTheAnglesAloneAtAnyScaleAndPlace) {
    const IVec3 places[] = {{0, 0, 0}, {-123456, 98765, 4321}, {1 << 27, -(1 << 27), 1 << 27}};
    for (const double radius : {300.0, 1e4, 1e8}) {
        for (const IVec3& place : places) {
            EXPECT_EQ(ends_context_at(40, 50, radius, place), 1) << radius;
            EXPECT_EQ(ends_context_at(120, 125, radius, place), 4) << radius;
        }
    }
    // A corner on its edge's end (a zero-length side) counts as no angle.
    EXPECT_EQ(edge_ends_context({0, 0, 0}, {10, 0, 0}, {0, 0, 0}, {10, 0, 0}), 0);
}

}  // namespace
}  // namespace pmc::codec

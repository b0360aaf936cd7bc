#include "attribute_compare.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace pmc::test {
namespace {

using codec::AttributeCoding;
using codec::AttributeInfo;

constexpr double k_pi = 3.14159265358979323846;

// How far a decoded component may be from the input's: 0 for exact codings.
double tolerance(const MeshAttribute& a, const AttributeInfo& info, std::uint32_t component) {
    switch (info.coding) {
        case AttributeCoding::integer:
        case AttributeCoding::exact:
            return 0;
        case AttributeCoding::octahedral:
            return std::sin(0.25 * k_pi / 180);  // a quarter of a degree
        case AttributeCoding::quantized: {
            double lo = INFINITY, hi = -INFINITY;
            for (std::size_t r = 0; r < a.rows(); ++r) {
                lo = std::min(lo, a.row(r)[component]);
                hi = std::max(hi, a.row(r)[component]);
            }
            const double step = (hi - lo) / ((1u << info.bits) - 1);
            return 0.5 * step * (1 + 1e-9) + 1e-7 * std::max(std::fabs(lo), std::fabs(hi));
        }
    }
    return 0;
}

bool rows_match(const MeshAttribute& original, const AttributeInfo& info,
                std::span<const double> expected, std::span<const double> actual) {
    if (expected.size() != actual.size())
        return false;
    for (std::uint32_t c = 0; c < expected.size(); ++c) {
        if (!(std::fabs(expected[c] - actual[c]) <= tolerance(original, info, c)))
            return false;
    }
    return true;
}

std::span<const double> corner_row(const MeshAttribute& a, std::size_t corner) {
    const std::uint32_t r = a.corners[corner];
    return r == MeshAttribute::k_no_row ? std::span<const double>() : a.row(r);
}

// Whether output face `g` of `decoded` (vertices mapped to the input's by vertex_order) is
// input face `f` with its attributes, corners aligned from `offset`.
bool face_matches(const Mesh& input, std::size_t f, const Mesh& decoded, std::size_t g,
                  std::span<const std::uint32_t> order, std::span<const AttributeInfo> infos,
                  std::size_t offset) {
    const std::size_t degree = input.face_degree(f);
    for (std::size_t j = 0; j < degree; ++j) {
        if (order[decoded.face(g)[j]] != input.face(f)[(j + offset) % degree])
            return false;
    }
    for (std::size_t i = 0; i < input.attributes.size(); ++i) {
        const MeshAttribute& a = input.attributes[i];
        const MeshAttribute& b = decoded.attributes[i];
        if (a.scope == AttributeScope::face && !rows_match(a, infos[i], a.row(f), b.row(g)))
            return false;
        for (std::size_t j = 0; a.scope == AttributeScope::corner && j < degree; ++j) {
            const std::size_t ca = input.face_offsets[f] + (j + offset) % degree;
            const std::size_t cb = decoded.face_offsets[g] + j;
            if (!rows_match(a, infos[i], corner_row(a, ca), corner_row(b, cb)))
                return false;
        }
    }
    return true;
}

}  // namespace

::testing::AssertionResult same_attributes(const Mesh& input, const Mesh& decoded,
                                           std::span<const std::uint32_t> order,
                                           std::span<const AttributeInfo> infos) {
    if (decoded.attributes.size() != input.attributes.size())
        return ::testing::AssertionFailure()
               << decoded.attributes.size() << " attributes, not " << input.attributes.size();
    if (decoded.metadata != input.metadata)
        return ::testing::AssertionFailure() << "metadata lines differ";
    for (std::size_t i = 0; i < input.attributes.size(); ++i) {
        const MeshAttribute& a = input.attributes[i];
        const MeshAttribute& b = decoded.attributes[i];
        if (b.name != a.name || b.scope != a.scope || b.meaning != a.meaning || b.type != a.type ||
            b.components != a.components || b.labels != a.labels ||
            b.component_names != a.component_names)
            return ::testing::AssertionFailure() << "attribute " << a.name << " changed its kind";
        if (a.scope != AttributeScope::vertex)
            continue;
        for (std::size_t v = 0; v < decoded.vertex_count(); ++v) {
            if (!rows_match(a, infos[i], a.row(order[v]), b.row(v)))
                return ::testing::AssertionFailure()
                       << "attribute " << a.name << " differs at input vertex " << order[v];
        }
    }
    std::multimap<std::uint32_t, std::size_t> by_lowest;  // input faces by their lowest vertex
    for (std::size_t f = 0; f < input.face_count(); ++f) {
        const std::span<const std::uint32_t> face = input.face(f);
        by_lowest.emplace(face.empty() ? 0 : *std::min_element(face.begin(), face.end()), f);
    }
    for (std::size_t g = 0; g < decoded.face_count(); ++g) {
        std::uint32_t lowest = 0;
        for (std::size_t j = 0; j < decoded.face_degree(g); ++j)
            lowest =
                j == 0 ? order[decoded.face(g)[0]] : std::min(lowest, order[decoded.face(g)[j]]);
        bool found = false;
        const auto [begin, end] = by_lowest.equal_range(lowest);
        for (auto it = begin; it != end && !found; ++it) {
            const std::size_t f = it->second;
            if (input.face_degree(f) != decoded.face_degree(g))
                continue;
            for (std::size_t offset = 0; offset < std::max<std::size_t>(1, input.face_degree(f));
                 ++offset) {
                if (face_matches(input, f, decoded, g, order, infos, offset)) {
                    found = true;
                    by_lowest.erase(it);
                    break;
                }
            }
        }
        if (!found)
            return ::testing::AssertionFailure()
                   << "output face " << g << " matches no input face with its attributes";
    }
    return ::testing::AssertionSuccess();
}

}  // namespace pmc::test

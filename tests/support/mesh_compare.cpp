#include "mesh_compare.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "pmc/codec/validate.hpp"

namespace pmc::test {

namespace {

// Every face as an oriented cycle rotated to start at its smallest vertex, plus the faces'
// order when sorted by those cycles: two meshes have the same faces exactly when their sorted
// canonical cycles are equal.
class CanonicalFaces {
  public:
    // `rename` maps each face index of `mesh` to the numbering the comparison uses.
    template <typename Rename>
    CanonicalFaces(const Mesh& mesh, Rename rename) {
        m_offsets.reserve(mesh.face_count() + 1);
        m_offsets.push_back(0);
        m_indices.reserve(mesh.face_indices.size());
        std::vector<std::uint32_t> cycle;
        for (std::size_t f = 0; f < mesh.face_count(); ++f) {
            cycle.clear();
            for (std::uint32_t v : mesh.face(f))
                cycle.push_back(rename(v));
            append_canonical(cycle);
        }
        m_sorted.resize(mesh.face_count());
        for (std::size_t f = 0; f < m_sorted.size(); ++f) {
            m_sorted[f] = static_cast<std::uint32_t>(f);
        }
        std::sort(m_sorted.begin(), m_sorted.end(),
                  [&](std::uint32_t a, std::uint32_t b) { return less(face(a), face(b)); });
    }

    std::size_t size() const { return m_sorted.size(); }
    std::span<const std::uint32_t> face(std::size_t f) const {
        return {m_indices.data() + m_offsets[f], m_offsets[f + 1] - m_offsets[f]};
    }
    // The face at position `rank` of the sorted order.
    std::uint32_t sorted(std::size_t rank) const { return m_sorted[rank]; }

    bool contains(std::span<const std::uint32_t> canonical) const {
        auto it = std::lower_bound(m_sorted.begin(), m_sorted.end(), canonical,
                                   [&](std::uint32_t f, std::span<const std::uint32_t> key) {
                                       return less(face(f), key);
                                   });
        return it != m_sorted.end() && std::ranges::equal(face(*it), canonical);
    }

    static bool less(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
        return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
    }

    static std::vector<std::uint32_t> canonical(std::span<const std::uint32_t> cycle) {
        std::vector<std::uint32_t> result(cycle.begin(), cycle.end());
        std::rotate(result.begin(), std::min_element(result.begin(), result.end()), result.end());
        return result;
    }

  private:
    void append_canonical(std::span<const std::uint32_t> cycle) {
        const std::vector<std::uint32_t> rotated = canonical(cycle);
        m_indices.insert(m_indices.end(), rotated.begin(), rotated.end());
        m_offsets.push_back(m_indices.size());
    }

    std::vector<std::uint32_t> m_indices;
    std::vector<std::size_t> m_offsets;
    std::vector<std::uint32_t> m_sorted;
};

std::string cycle_text(std::span<const std::uint32_t> cycle) {
    std::string text = "(";
    for (std::size_t k = 0; k < cycle.size(); ++k) {
        if (k > 0)
            text += ' ';
        text += std::to_string(cycle[k]);
    }
    return text + ")";
}

std::string point_text(const Vec3d& p) {
    std::ostringstream out;
    out << std::setprecision(17) << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
    return out.str();
}

::testing::AssertionResult check_permutation(std::span<const std::uint32_t> vertex_order,
                                             std::size_t vertex_count) {
    if (vertex_order.size() != vertex_count) {
        return ::testing::AssertionFailure() << "vertex_order has " << vertex_order.size()
                                             << " entries for " << vertex_count << " vertices";
    }
    std::vector<std::uint32_t> decoded_of(vertex_count, UINT32_MAX);
    for (std::size_t i = 0; i < vertex_order.size(); ++i) {
        const std::uint32_t original = vertex_order[i];
        if (original >= vertex_count) {
            return ::testing::AssertionFailure()
                   << "vertex_order[" << i << "] = " << original << " is out of range (the "
                   << "original has " << vertex_count << " vertices)";
        }
        if (decoded_of[original] != UINT32_MAX) {
            return ::testing::AssertionFailure()
                   << "vertex_order is not a permutation: decoded vertices " << decoded_of[original]
                   << " and " << i << " both map to original vertex " << original;
        }
        decoded_of[original] = static_cast<std::uint32_t>(i);
    }
    return ::testing::AssertionSuccess();
}

// Describes the first face in which the sorted canonical faces of the two meshes differ.
::testing::AssertionResult compare_faces(const Mesh& original, const Mesh& decoded,
                                         std::span<const std::uint32_t> vertex_order) {
    const CanonicalFaces want(original, [](std::uint32_t v) { return v; });
    const CanonicalFaces got(decoded, [&](std::uint32_t v) { return vertex_order[v]; });
    std::size_t a = 0;
    std::size_t b = 0;
    while (a < want.size() || b < got.size()) {
        const bool have_a = a < want.size();
        const bool have_b = b < got.size();
        if (have_a && have_b &&
            std::ranges::equal(want.face(want.sorted(a)), got.face(got.sorted(b)))) {
            ++a;
            ++b;
            continue;
        }
        const bool original_missing =
            have_a &&
            (!have_b || CanonicalFaces::less(want.face(want.sorted(a)), got.face(got.sorted(b))));
        auto failure = ::testing::AssertionFailure();
        failure << "faces differ (" << original.face_count() << " original, "
                << decoded.face_count() << " decoded): ";
        if (original_missing) {
            const std::uint32_t f = want.sorted(a);
            return failure << "original face " << f << " " << cycle_text(original.face(f))
                           << " is missing from the decoded mesh";
        }
        const std::uint32_t f = got.sorted(b);
        std::vector<std::uint32_t> reversed(got.face(f).begin(), got.face(f).end());
        std::reverse(reversed.begin(), reversed.end());
        failure << "decoded face " << f << " " << cycle_text(decoded.face(f))
                << ", in original numbering " << cycle_text(got.face(f))
                << ", is not an original face";
        if (want.contains(CanonicalFaces::canonical(reversed))) {
            failure << " (the original has it with the opposite orientation)";
        }
        return failure;
    }
    return ::testing::AssertionSuccess();
}

// Lines and points in the original's order, over the original's vertices.
::testing::AssertionResult compare_lines_and_points(const Mesh& original, const Mesh& decoded,
                                                    std::span<const std::uint32_t> vertex_order) {
    if (decoded.line_offsets != original.line_offsets) {
        return ::testing::AssertionFailure()
               << "lines differ: " << original.line_count() << " original, " << decoded.line_count()
               << " decoded, or their lengths";
    }
    auto renamed = [&](std::uint32_t v) {
        return v < vertex_order.size() ? vertex_order[v] : UINT32_MAX;
    };
    for (std::size_t i = 0; i < original.line_indices.size(); ++i) {
        if (renamed(decoded.line_indices[i]) != original.line_indices[i]) {
            return ::testing::AssertionFailure() << "line index " << i << " differs";
        }
    }
    if (decoded.point_indices.size() != original.point_indices.size()) {
        return ::testing::AssertionFailure()
               << "points differ: " << original.point_indices.size() << " original, "
               << decoded.point_indices.size() << " decoded";
    }
    for (std::size_t i = 0; i < original.point_indices.size(); ++i) {
        if (renamed(decoded.point_indices[i]) != original.point_indices[i])
            return ::testing::AssertionFailure() << "point " << i << " differs";
    }
    return ::testing::AssertionSuccess();
}

::testing::AssertionResult compare_positions(const Mesh& original, const Mesh& decoded,
                                             std::span<const std::uint32_t> vertex_order,
                                             double step) {
    for (std::size_t i = 0; i < decoded.vertex_count(); ++i) {
        const Vec3d& got = decoded.positions[i];
        const Vec3d& want = original.positions[vertex_order[i]];
        for (int axis = 0; axis < 3; ++axis) {
            const double error = std::abs(got[axis] - want[axis]);
            // Half a step, plus the rounding of min + node * step in double: a few ulps
            // of the coordinate's magnitude (it matters at 24 bits, where a cell is ~1e-7).
            const double magnitude = std::max(std::abs(got[axis]), std::abs(want[axis]));
            const double tolerance =
                step / 2 + 1e-9 * step + 8 * std::numeric_limits<double>::epsilon() * magnitude;
            if (!(error <= tolerance)) {
                return ::testing::AssertionFailure()
                       << "decoded vertex " << i << " " << point_text(got) << " is "
                       << std::setprecision(6) << error / step << " cells from original vertex "
                       << vertex_order[i] << " " << point_text(want) << " on axis "
                       << "xyz"[axis] << " (at most 0.5 allowed, step " << step << ")";
            }
        }
    }
    return ::testing::AssertionSuccess();
}

using Cell = std::array<std::int64_t, 3>;

// Quantization nodes as the codec computes them: round((p - min) / step), clamped to the grid's
// round(longest side / step) + 1 nodes.
class CellGrid {
  public:
    CellGrid(const Mesh& original, double step) : m_step(step) {
        Vec3d high{};
        if (!original.positions.empty())
            m_min = high = original.positions[0];
        for (const Vec3d& p : original.positions) {
            for (int axis = 0; axis < 3; ++axis) {
                m_min[axis] = std::min(m_min[axis], p[axis]);
                high[axis] = std::max(high[axis], p[axis]);
            }
        }
        double longest = 0;
        for (int axis = 0; axis < 3; ++axis)
            longest = std::max(longest, high[axis] - m_min[axis]);
        m_cells = std::llround(longest / step) + 1;
    }

    Cell cell(const Vec3d& p) const {
        Cell c{};
        for (int axis = 0; axis < 3; ++axis) {
            const double index = std::floor((p[axis] - m_min[axis]) / m_step + 0.5);
            c[axis] = std::clamp<std::int64_t>(static_cast<std::int64_t>(index), 0, m_cells - 1);
        }
        return c;
    }

  private:
    Vec3d m_min{};
    double m_step;
    std::int64_t m_cells = 1;
};

std::string cell_text(const Cell& c) {
    return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
           ")";
}

}  // namespace

::testing::AssertionResult same_mesh_exactly(const Mesh& original, const Mesh& decoded,
                                             std::span<const std::uint32_t> vertex_order,
                                             double step) {
    if (original.vertex_count() != decoded.vertex_count()) {
        return ::testing::AssertionFailure()
               << "vertex counts differ: " << original.vertex_count() << " original, "
               << decoded.vertex_count() << " decoded";
    }
    if (original.face_count() != decoded.face_count()) {
        return ::testing::AssertionFailure() << "face counts differ: " << original.face_count()
                                             << " original, " << decoded.face_count() << " decoded";
    }
    if (auto permutation = check_permutation(vertex_order, original.vertex_count()); !permutation) {
        return permutation;
    }
    for (std::size_t f = 0; f < decoded.face_count(); ++f) {
        for (std::uint32_t v : decoded.face(f)) {
            if (v >= decoded.vertex_count()) {
                return ::testing::AssertionFailure()
                       << "decoded face " << f << " uses vertex " << v << ", out of range";
            }
        }
    }
    if (auto faces = compare_faces(original, decoded, vertex_order); !faces)
        return faces;
    if (auto elements = compare_lines_and_points(original, decoded, vertex_order); !elements)
        return elements;
    return compare_positions(original, decoded, vertex_order, step);
}

::testing::AssertionResult same_mesh_by_position(const Mesh& original, const Mesh& decoded,
                                                 double step) {
    if (original.vertex_count() != decoded.vertex_count()) {
        return ::testing::AssertionFailure()
               << "vertex counts differ: " << original.vertex_count() << " original, "
               << decoded.vertex_count() << " decoded";
    }
    if (!(step > 0))
        return ::testing::AssertionFailure() << "step " << step << " is not positive";
    const CellGrid grid(original, step);
    std::vector<std::pair<Cell, std::uint32_t>> cells;
    cells.reserve(original.vertex_count());
    for (std::size_t v = 0; v < original.vertex_count(); ++v) {
        cells.emplace_back(grid.cell(original.positions[v]), static_cast<std::uint32_t>(v));
    }
    std::sort(cells.begin(), cells.end());
    for (std::size_t k = 1; k < cells.size(); ++k) {
        if (cells[k].first == cells[k - 1].first) {
            return ::testing::AssertionFailure()
                   << "cannot match vertices by position: original vertices " << cells[k - 1].second
                   << " and " << cells[k].second << " share quantization cell "
                   << cell_text(cells[k].first) << " at step " << step;
        }
    }
    std::vector<std::uint32_t> vertex_order(decoded.vertex_count());
    for (std::size_t i = 0; i < decoded.vertex_count(); ++i) {
        const Cell cell = grid.cell(decoded.positions[i]);
        auto it =
            std::lower_bound(cells.begin(), cells.end(), std::make_pair(cell, std::uint32_t{0}));
        if (it == cells.end() || it->first != cell) {
            return ::testing::AssertionFailure()
                   << "decoded vertex " << i << " " << point_text(decoded.positions[i])
                   << " lies in cell " << cell_text(cell) << ", where the original has no vertex";
        }
        vertex_order[i] = it->second;
    }
    return same_mesh_exactly(original, decoded, vertex_order, step);
}

::testing::AssertionResult is_valid_manifold(const Mesh& mesh) {
    const Status status = validate_mesh(mesh);
    if (status.ok())
        return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "not a valid manifold (" << error_code_name(status.error().code)
           << "): " << status.error().message;
}

}  // namespace pmc::test

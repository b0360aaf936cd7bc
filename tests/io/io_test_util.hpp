#pragma once
// Helpers shared by the mesh-file tests: error assertions, bit-exact mesh comparison, a mesh
// full of awkward doubles, and a builder for binary PLY bytes of either endianness.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::test {

// The result failed with `code` and its message contains every one of `parts`.
template <typename T>
::testing::AssertionResult fails_with(const Result<T>& result, ErrorCode code,
                                      std::initializer_list<std::string_view> parts) {
    if (result.ok())
        return ::testing::AssertionFailure() << "succeeded, expected an error";
    const Error& error = result.error();
    if (error.code != code) {
        return ::testing::AssertionFailure()
               << "code is '" << error_code_name(error.code) << "', expected '"
               << error_code_name(code) << "'; message: " << error.message;
    }
    for (const std::string_view part : parts) {
        if (error.message.find(part) == std::string::npos) {
            return ::testing::AssertionFailure()
                   << "message lacks \"" << part << "\": " << error.message;
        }
    }
    return ::testing::AssertionSuccess() << error.message;
}

inline bool same_double_bits(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Whether attribute names (name, component_names) and metadata lines are compared too: a file
// round trip through the same format keeps them, one through another format renames them.
enum class AttributeNames { compare, ignore };

// The values of corner `corner`'s row, or empty when it has none.
inline std::vector<double> corner_values(const MeshAttribute& a, std::size_t corner) {
    const std::uint32_t row = a.corners.at(corner);
    if (row == MeshAttribute::k_no_row)
        return {};
    const std::span<const double> values = a.row(row);
    return {values.begin(), values.end()};
}

// The label text of face f, or "(none)".
inline std::string label_text(const MeshAttribute& a, std::size_t f) {
    const double value = a.values.at(f);
    return value < 0 ? std::string("(none)") : a.labels.at(static_cast<std::size_t>(value));
}

// Two attributes hold the same data: same meaning, scope, type and shape; vertex and face rows
// bit-identical; corner attributes give every corner the same values (the tables may differ:
// a PLY face list has a row per corner where OBJ shares rows); labels give every face the same
// text (the label lists may be ordered differently).
inline ::testing::AssertionResult same_attribute(const MeshAttribute& e, const MeshAttribute& a,
                                                 const Mesh& mesh, AttributeNames names) {
    auto fail = [&]() { return ::testing::AssertionFailure() << "attribute " << e.name << ": "; };
    if (names == AttributeNames::compare &&
        (e.name != a.name || e.component_names != a.component_names)) {
        return fail() << "named " << a.name << " (or its components differ)";
    }
    if (e.meaning != a.meaning || e.scope != a.scope || e.type != a.type ||
        e.components != a.components) {
        return fail() << "meaning, scope, type or components differ";
    }
    if (e.meaning == AttributeMeaning::label) {
        for (std::size_t f = 0; f < mesh.face_count(); ++f) {
            if (label_text(e, f) != label_text(a, f))
                return fail() << "face " << f << " is " << label_text(a, f);
        }
        return ::testing::AssertionSuccess();
    }
    if (e.scope != AttributeScope::corner) {
        if (e.values.size() != a.values.size())
            return fail() << a.values.size() << " values, expected " << e.values.size();
        for (std::size_t i = 0; i < e.values.size(); ++i) {
            if (!same_double_bits(e.values[i], a.values[i]))
                return fail() << "value " << i << " is " << a.values[i] << ", not " << e.values[i];
        }
        return ::testing::AssertionSuccess();
    }
    if (e.corners.size() != a.corners.size())
        return fail() << a.corners.size() << " corners, expected " << e.corners.size();
    for (std::size_t c = 0; c < e.corners.size(); ++c) {
        const std::vector<double> x = corner_values(e, c);
        const std::vector<double> y = corner_values(a, c);
        if (x.size() != y.size() || !std::equal(x.begin(), x.end(), y.begin(), same_double_bits))
            return fail() << "corner " << c << " differs";
    }
    return ::testing::AssertionSuccess();
}

// The attributes with the vertex ones first, each group in the mesh's order: files hold the
// vertex properties before the face ones (PLY), so that is the order a round trip keeps.
inline std::vector<const MeshAttribute*> in_file_order(const Mesh& mesh) {
    std::vector<const MeshAttribute*> order;
    for (const bool vertex : {true, false}) {
        for (const MeshAttribute& a : mesh.attributes) {
            if ((a.scope == AttributeScope::vertex) == vertex)
                order.push_back(&a);
        }
    }
    return order;
}

// Same vertex count with bit-identical coordinates, identical faces (same order, same corner
// order), the same attributes in the same order (in_file_order, same_attribute) and, when
// names are compared,
// the same metadata lines: what a file round trip must give.
inline ::testing::AssertionResult same_mesh_bits(const Mesh& expected, const Mesh& actual,
                                                 AttributeNames names = AttributeNames::compare) {
    if (expected.vertex_count() != actual.vertex_count()) {
        return ::testing::AssertionFailure() << "vertex count " << actual.vertex_count()
                                             << ", expected " << expected.vertex_count();
    }
    for (std::size_t v = 0; v < expected.vertex_count(); ++v) {
        for (std::size_t axis = 0; axis < 3; ++axis) {
            const double a = expected.positions[v][axis];
            const double b = actual.positions[v][axis];
            if (!same_double_bits(a, b)) {
                return ::testing::AssertionFailure()
                       << "vertex " << v << " axis " << axis << ": " << b << " (bits "
                       << std::bit_cast<std::uint64_t>(b) << "), expected " << a << " (bits "
                       << std::bit_cast<std::uint64_t>(a) << ")";
            }
        }
    }
    if (expected.face_offsets != actual.face_offsets) {
        return ::testing::AssertionFailure() << "face offsets differ";
    }
    if (expected.face_indices != actual.face_indices) {
        return ::testing::AssertionFailure() << "face indices differ";
    }
    if (expected.attributes.size() != actual.attributes.size()) {
        return ::testing::AssertionFailure() << actual.attributes.size() << " attributes, expected "
                                             << expected.attributes.size();
    }
    const std::vector<const MeshAttribute*> e = in_file_order(expected);
    const std::vector<const MeshAttribute*> a = in_file_order(actual);
    for (std::size_t i = 0; i < e.size(); ++i) {
        auto same = same_attribute(*e[i], *a[i], expected, names);
        if (!same)
            return same;
    }
    if (names == AttributeNames::compare && expected.metadata != actual.metadata) {
        return ::testing::AssertionFailure() << "metadata lines differ";
    }
    return ::testing::AssertionSuccess();
}

// The mesh without its attributes and metadata lines: what every writer keeps.
inline Mesh geometry_of(Mesh mesh) {
    mesh.attributes.clear();
    mesh.metadata.clear();
    return mesh;
}

// Doubles that naive printing gets wrong, on a closed, consistently oriented polygon mesh
// with faces of degree 3, 4, 5, 8 and 9: an octagonal prism (bottom 0..7, top 8..15) whose
// first side is a pentagon through an extra top vertex 16 and whose third side is split into
// two triangles.
inline Mesh awkward_mesh() {
    const double values[] = {1e-300,
                             -0.0,
                             0.1,
                             1.0 / 3.0,
                             123456789.123456789,
                             -1e300,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::min(),
                             0.30000000000000004,
                             2.5,
                             -7.0e-5,
                             std::nextafter(1.0, 2.0),
                             9007199254740993.0,
                             6.02214076e23,
                             -1.0 / 7.0,
                             0.0};
    constexpr std::uint32_t k_value_count = sizeof(values) / sizeof(values[0]);
    Mesh mesh;
    for (std::uint32_t v = 0; v < 17; ++v) {
        mesh.positions.push_back({values[v % k_value_count], values[(v * 5 + 1) % k_value_count],
                                  values[(v * 11 + 3) % k_value_count]});
    }
    mesh.add_face({7, 6, 5, 4, 3, 2, 1, 0});
    mesh.add_face({8, 16, 9, 10, 11, 12, 13, 14, 15});
    mesh.add_face({0, 1, 9, 16, 8});
    mesh.add_face({1, 2, 10, 9});
    mesh.add_face({2, 3, 11});
    mesh.add_face({2, 11, 10});
    for (std::uint32_t i = 3; i < 8; ++i) {
        const std::uint32_t j = (i + 1) % 8;
        mesh.add_face({i, j, j + 8, i + 8});
    }
    return mesh;
}

// Builds a binary PLY body value by value in the chosen byte order.
class PlyBytes {
  public:
    explicit PlyBytes(bool big_endian) : m_big(big_endian) {}

    template <typename T>
    PlyBytes& put(T value) {
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, &value, sizeof(T));
        const bool swap = m_big != (std::endian::native == std::endian::big);
        for (std::size_t i = 0; swap && i < sizeof(T) / 2; ++i) {
            std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
        }
        m_bytes.append(reinterpret_cast<const char*>(bytes), sizeof(T));
        return *this;
    }
    PlyBytes& text(std::string_view s) {
        m_bytes.append(s);
        return *this;
    }
    const std::string& str() const { return m_bytes; }

  private:
    bool m_big;
    std::string m_bytes;
};

}  // namespace pmc::test

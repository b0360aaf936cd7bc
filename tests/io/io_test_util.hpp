#pragma once
// Helpers shared by the mesh-file tests: error assertions, bit-exact mesh comparison, a mesh
// full of awkward doubles, and a builder for binary PLY bytes of either endianness.

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>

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

// Same vertex count with bit-identical coordinates, and identical faces (same order, same
// corner order): what a file round trip must give.
inline ::testing::AssertionResult same_mesh_bits(const Mesh& expected, const Mesh& actual) {
    if (expected.vertex_count() != actual.vertex_count()) {
        return ::testing::AssertionFailure() << "vertex count " << actual.vertex_count()
                                             << ", expected " << expected.vertex_count();
    }
    for (std::size_t v = 0; v < expected.vertex_count(); ++v) {
        for (std::size_t axis = 0; axis < 3; ++axis) {
            const double a = expected.positions[v][axis];
            const double b = actual.positions[v][axis];
            if (std::bit_cast<std::uint64_t>(a) != std::bit_cast<std::uint64_t>(b)) {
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
    return ::testing::AssertionSuccess();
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

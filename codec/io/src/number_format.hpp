#pragma once
// Numbers as text for the writers. Doubles use std::to_chars' shortest representation that
// reads back to the same bits (so "0.1" stays "0.1", 1/3 gets its 16 or 17 digits, -0.0 is
// "-0", subnormals survive); std::from_chars in the readers is its exact inverse.

#include <charconv>
#include <cstdint>
#include <string>

#include "pmc/codec/mesh.hpp"

namespace pmc::io::detail {

inline void append_double(std::string& out, double value) {
    char buffer[32];  // the longest shortest form, "-2.2250738585072014e-308", is 24 chars
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, result.ptr);
}

inline void append_uint(std::string& out, std::uint64_t value) {
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, result.ptr);
}

// "x y z\n", the vertex line of every text format (OBJ puts "v " before it).
inline void append_point_line(std::string& out, const Vec3d& p) {
    append_double(out, p[0]);
    out += ' ';
    append_double(out, p[1]);
    out += ' ';
    append_double(out, p[2]);
    out += '\n';
}

}  // namespace pmc::io::detail

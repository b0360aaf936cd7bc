// PLY output, ASCII or binary of either endianness, always exact:
// - Binary positions are stored as float when every coordinate of the mesh converts to float
//   and back unchanged (meshes that came from float files), else as double.
// - ASCII positions are declared double and written in shortest round-trip form.
// - Index and list-count types are the smallest unsigned types that hold the mesh's vertex
//   indices and face degrees (no limit on degree or vertex count). Faces are written as they
//   are: any degree, repeated vertices.
// - Lines become an `edge` element (vertex1, vertex2), the one PLY convention for them that
//   common tools read: a polyline of n > 2 vertices is written as its n - 1 segments, which
//   not_written_ply() reports, and so are points, which PLY cannot hold. Without lines the
//   element is left out, so the files of line-free meshes stay as they were.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <utility>

#include "formats.hpp"
#include "number_format.hpp"
#include "ply_header.hpp"

namespace pmc::io::detail {

namespace {

bool float_is_exact(double value) {
    if (!(std::abs(value) <= static_cast<double>(std::numeric_limits<float>::max()))) {
        return false;  // also NaN; converting an out-of-range double to float is undefined
    }
    return static_cast<double>(static_cast<float>(value)) == value;
}

bool positions_fit_float(const Mesh& mesh) {
    for (const Vec3d& p : mesh.positions) {
        if (!float_is_exact(p[0]) || !float_is_exact(p[1]) || !float_is_exact(p[2])) {
            return false;
        }
    }
    return true;
}

PlyType smallest_unsigned_for(std::uint64_t max_value) {
    if (max_value <= 0xff)
        return PlyType::uint8;
    if (max_value <= 0xffff)
        return PlyType::uint16;
    return PlyType::uint32;
}

std::size_t segment_count(const Mesh& mesh) {
    std::size_t segments = 0;
    for (std::size_t l = 0; l < mesh.line_count(); ++l) {
        const std::size_t length = mesh.line(l).size();
        segments += length == 0 ? 0 : length - 1;
    }
    return segments;
}

struct PlyLayout {
    PlyType position = PlyType::float64;
    PlyType count = PlyType::uint8;
    PlyType index = PlyType::uint32;
};

PlyLayout choose_layout(const Mesh& mesh, PlyEncoding encoding) {
    PlyLayout layout;
    if (encoding != PlyEncoding::ascii && positions_fit_float(mesh)) {
        layout.position = PlyType::float32;
    }
    std::size_t max_degree = 0;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        max_degree = std::max(max_degree, mesh.face_degree(f));
    }
    layout.count = smallest_unsigned_for(max_degree);
    layout.index = smallest_unsigned_for(mesh.vertex_count() == 0 ? 0 : mesh.vertex_count() - 1);
    return layout;
}

const char* encoding_name(PlyEncoding encoding) {
    switch (encoding) {
        case PlyEncoding::ascii:
            return "ascii";
        case PlyEncoding::binary_little_endian:
            return "binary_little_endian";
        case PlyEncoding::binary_big_endian:
            return "binary_big_endian";
    }
    return "ascii";
}

void append_header(std::string& out, const Mesh& mesh, PlyEncoding encoding,
                   const PlyLayout& layout) {
    out += "ply\nformat ";
    out += encoding_name(encoding);
    out += " 1.0\ncomment pmc\nelement vertex ";
    append_uint(out, mesh.vertex_count());
    for (const char* axis : {"x", "y", "z"}) {
        out += "\nproperty ";
        out += ply_type_name(layout.position);
        out += ' ';
        out += axis;
    }
    out += "\nelement face ";
    append_uint(out, mesh.face_count());
    out += "\nproperty list ";
    out += ply_type_name(layout.count);
    out += ' ';
    out += ply_type_name(layout.index);
    out += " vertex_indices\n";
    if (const std::size_t segments = segment_count(mesh); segments != 0) {
        out += "element edge ";
        append_uint(out, segments);
        for (const char* end : {"vertex1", "vertex2"}) {
            out += "\nproperty ";
            out += ply_type_name(layout.index);
            out += ' ';
            out += end;
        }
        out += '\n';
    }
    out += "end_header\n";
}

// Calls emit(a, b) for every segment of every line, in order.
template <class Emit>
void for_each_segment(const Mesh& mesh, Emit&& emit) {
    for (std::size_t l = 0; l < mesh.line_count(); ++l) {
        const std::span<const std::uint32_t> line = mesh.line(l);
        for (std::size_t k = 1; k < line.size(); ++k)
            emit(line[k - 1], line[k]);
    }
}

void append_ascii_segments(std::string& out, const Mesh& mesh) {
    for_each_segment(mesh, [&out](std::uint32_t a, std::uint32_t b) {
        append_uint(out, a);
        out += ' ';
        append_uint(out, b);
        out += '\n';
    });
}

class BinaryWriter {
  public:
    BinaryWriter(std::string& out, bool big_endian)
        : m_out(out), m_swap(big_endian != (std::endian::native == std::endian::big)) {}

    template <typename T>
    void put(T value) {
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, &value, sizeof(T));
        if (m_swap) {
            for (std::size_t i = 0; i < sizeof(T) / 2; ++i) {
                std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
            }
        }
        m_out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
    }

    // Integer values of a type chosen by choose_layout, so they always fit.
    void put_unsigned(PlyType type, std::uint64_t value) {
        switch (type) {
            case PlyType::uint8:
                put(static_cast<std::uint8_t>(value));
                break;
            case PlyType::uint16:
                put(static_cast<std::uint16_t>(value));
                break;
            default:
                put(static_cast<std::uint32_t>(value));
                break;
        }
    }

  private:
    std::string& m_out;
    bool m_swap;
};

void append_binary_body(std::string& out, const Mesh& mesh, const PlyLayout& layout,
                        bool big_endian) {
    BinaryWriter writer(out, big_endian);
    for (const Vec3d& p : mesh.positions) {
        for (const double value : p) {
            if (layout.position == PlyType::float32) {
                writer.put(static_cast<float>(value));
            } else {
                writer.put(value);
            }
        }
    }
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        writer.put_unsigned(layout.count, mesh.face_degree(f));
        for (const std::uint32_t v : mesh.face(f))
            writer.put_unsigned(layout.index, v);
    }
    for_each_segment(mesh, [&](std::uint32_t a, std::uint32_t b) {
        writer.put_unsigned(layout.index, a);
        writer.put_unsigned(layout.index, b);
    });
}

}  // namespace

std::string format_ply(const Mesh& mesh, PlyEncoding encoding) {
    const PlyLayout layout = choose_layout(mesh, encoding);
    std::string out;
    append_header(out, mesh, encoding, layout);
    if (encoding == PlyEncoding::ascii) {
        append_ascii_body(out, mesh);
        append_ascii_segments(out, mesh);
    } else {
        out.reserve(out.size() + mesh.vertex_count() * 3 * ply_type_size(layout.position) +
                    mesh.face_count() * ply_type_size(layout.count) +
                    (mesh.face_indices.size() + 2 * segment_count(mesh)) *
                        ply_type_size(layout.index));
        append_binary_body(out, mesh, layout, encoding == PlyEncoding::binary_big_endian);
    }
    return out;
}

NotKept not_written_ply(const Mesh& mesh) {
    NotKept changed;
    std::size_t long_lines = 0;
    for (std::size_t l = 0; l < mesh.line_count(); ++l)
        long_lines += mesh.line(l).size() > 2 ? 1 : 0;
    if (long_lines != 0) {
        changed.push_back("PLY edges hold only segments (" + grouped_count(long_lines) +
                          (long_lines == 1 ? " polyline" : " polylines") +
                          " of more than 2 vertices written as " +
                          grouped_count(segment_count(mesh)) + " segments)");
    }
    if (!mesh.point_indices.empty()) {
        changed.push_back("PLY cannot hold points (" + grouped_count(mesh.point_indices.size()) +
                          (mesh.point_indices.size() == 1 ? " point" : " points") + " dropped)");
    }
    return changed;
}

}  // namespace pmc::io::detail

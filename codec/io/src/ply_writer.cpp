// PLY output, ASCII or binary of either endianness, always exact:
// - Binary positions are stored as float when every coordinate of the mesh converts to float
//   and back unchanged (meshes that came from float files), else as double.
// - ASCII positions are declared double and written in shortest round-trip form.
// - Index and list-count types are the smallest unsigned types that hold the mesh's vertex
//   indices and face degrees (no limit on degree or vertex count).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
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
    out += " vertex_indices\nend_header\n";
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
}

}  // namespace

std::string format_ply(const Mesh& mesh, PlyEncoding encoding) {
    const PlyLayout layout = choose_layout(mesh, encoding);
    std::string out;
    append_header(out, mesh, encoding, layout);
    if (encoding == PlyEncoding::ascii) {
        append_ascii_body(out, mesh);
    } else {
        out.reserve(out.size() + mesh.vertex_count() * 3 * ply_type_size(layout.position) +
                    mesh.face_count() * ply_type_size(layout.count) +
                    mesh.face_indices.size() * ply_type_size(layout.index));
        append_binary_body(out, mesh, layout, encoding == PlyEncoding::binary_big_endian);
    }
    return out;
}

}  // namespace pmc::io::detail

// libFuzzer target: the OFF, OBJ and PLY readers on hostile bytes (every input is tried as all
// three). What a reader accepts must be a well-formed Mesh (offsets that never decrease, faces
// of any degree, lines of 2+ vertices, every index in range, finite coordinates), must come
// back identical, lines and points included, when written in the same format and read again
// (the writers' promise: what one format's reader gives, its writer holds), and must pass the
// format's head check (the check that refuses a file before its body is read must never refuse
// one the reader takes).
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "formats.hpp"
#include "fuzz_support.hpp"
#include "pmc/io/mesh_file.hpp"

namespace {

using pmc::fuzz::check;

void check_well_formed(const pmc::Mesh& mesh) {
    check(!mesh.face_offsets.empty() && mesh.face_offsets.front() == 0, "offsets start at 0");
    check(mesh.face_offsets.back() == mesh.face_indices.size(), "offsets end at the indices");
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
        check(mesh.face_offsets[f] <= mesh.face_offsets[f + 1], "offsets never decrease");
    check(!mesh.line_offsets.empty() && mesh.line_offsets.front() == 0, "line offsets start at 0");
    check(mesh.line_offsets.back() == mesh.line_indices.size(), "line offsets end at the indices");
    for (std::size_t l = 0; l < mesh.line_count(); ++l)
        check(mesh.line_offsets[l] + 2 <= mesh.line_offsets[l + 1], "lines have 2+ vertices");
    for (const auto* indices : {&mesh.face_indices, &mesh.line_indices, &mesh.point_indices}) {
        for (const std::uint32_t v : *indices)
            check(v < mesh.vertex_count(), "indices in range");
    }
    for (const pmc::Vec3d& p : mesh.positions)
        check(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]), "finite");
}

bool same_mesh(const pmc::Mesh& a, const pmc::Mesh& b) {
    if (a.face_offsets != b.face_offsets || a.face_indices != b.face_indices ||
        a.line_offsets != b.line_offsets || a.line_indices != b.line_indices ||
        a.point_indices != b.point_indices || a.positions.size() != b.positions.size())
        return false;
    for (std::size_t v = 0; v < a.positions.size(); ++v) {
        for (int axis = 0; axis < 3; ++axis) {
            // Bit for bit, but -0 and +0 may trade places in a text format.
            if (a.positions[v][axis] != b.positions[v][axis])
                return false;
        }
    }
    return true;
}

void check_head(pmc::io::MeshFormat format, std::string_view bytes) {
    using pmc::io::detail::check_off_head;
    using pmc::io::detail::check_ply_head;
    for (const std::size_t head : {bytes.size(), bytes.size() / 2, std::size_t{7}}) {
        const std::string_view prefix = bytes.substr(0, head);
        const pmc::Status status = format == pmc::io::MeshFormat::off
                                       ? check_off_head(prefix, bytes.size(), "fuzz")
                                       : check_ply_head(prefix, bytes.size(), "fuzz");
        check(status.ok(), "the head check accepts every file the reader accepts");
    }
}

void parse_and_check(std::string_view bytes, pmc::io::MeshFormat format) {
    const auto mesh = pmc::io::parse_mesh(bytes, format, "fuzz");
    if (!mesh.ok())
        return;
    check_well_formed(*mesh);
    if (format != pmc::io::MeshFormat::obj)
        check_head(format, pmc::io::detail::without_byte_order_mark(bytes));  // as the facade
    const std::string written = pmc::io::format_mesh(*mesh, format);
    const auto again = pmc::io::parse_mesh(written, format, "fuzz again");
    check(again.ok(), "what a writer writes, its reader reads");
    check(same_mesh(*mesh, *again), "a written mesh reads back the same");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    for (const auto format :
         {pmc::io::MeshFormat::off, pmc::io::MeshFormat::obj, pmc::io::MeshFormat::ply}) {
        parse_and_check(bytes, format);
    }
    return 0;
}

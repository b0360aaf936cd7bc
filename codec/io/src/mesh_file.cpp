// The facade of mesh_file.hpp: picks the format, reads whole files through the file layer
// (file.hpp) with the format's header check, and writes atomically. The formats themselves live
// in off_format.cpp, obj_format.cpp and ply_*.cpp.

#include "pmc/io/mesh_file.hpp"

#include <cassert>
#include <cctype>

#include "formats.hpp"

namespace pmc::io {

const char* format_name(MeshFormat format) {
    switch (format) {
        case MeshFormat::off:
            return "off";
        case MeshFormat::obj:
            return "obj";
        case MeshFormat::ply:
            return "ply";
    }
    return "?";
}

Result<MeshFormat> format_from_path(const std::filesystem::path& path) {
    std::string extension = path.extension().string();
    for (char& c : extension)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (extension == ".off")
        return MeshFormat::off;
    if (extension == ".obj")
        return MeshFormat::obj;
    if (extension == ".ply")
        return MeshFormat::ply;
    return make_error(ErrorCode::invalid_argument,
                      std::string("'")
                          .append(path.string())
                          .append("': unknown mesh file extension (expected .off, .obj or .ply)"));
}

std::string not_kept_text(const NotKept& not_kept, std::string_view separator) {
    std::string text;
    for (const std::string& item : not_kept) {
        if (!text.empty())
            text += separator;
        text += item;
    }
    return text;
}

namespace {

Result<Mesh> parse_format(std::string_view bytes, MeshFormat format, const std::string& name,
                          detail::NotKeptTally& not_kept) {
    bytes = detail::without_byte_order_mark(bytes);
    switch (format) {
        case MeshFormat::off:
            return detail::parse_off(bytes, name, not_kept);
        case MeshFormat::obj:
            return detail::parse_obj(bytes, name, not_kept);
        case MeshFormat::ply:
            return detail::parse_ply(bytes, name, not_kept);
    }
    return make_error(ErrorCode::invalid_argument, "unknown mesh format");
}

}  // namespace

Result<MeshContents> parse_mesh_contents(std::string_view bytes, MeshFormat format,
                                         const std::string& name) {
    detail::NotKeptTally not_kept;
    PMC_TRY_ASSIGN(Mesh mesh, parse_format(bytes, format, name, not_kept));
    return MeshContents{std::move(mesh), not_kept.items()};
}

Result<Mesh> parse_mesh(std::string_view bytes, MeshFormat format, const std::string& name) {
    detail::NotKeptTally ignored;
    return parse_format(bytes, format, name, ignored);
}

Result<MeshFileBytes> read_mesh_bytes(const std::filesystem::path& path,
                                      const ReadMeshOptions& options) {
    PMC_TRY_ASSIGN(const MeshFormat format, format_from_path(path));
    PMC_TRY_ASSIGN(const InputFile file, InputFile::open(path, options.open));
    const std::string name = path.string();
    HeadCheck check;
    if (format == MeshFormat::off) {
        check = [&](std::string_view head, std::uint64_t size) {
            const std::string_view text = detail::without_byte_order_mark(head);
            return detail::check_off_head(text, size - (head.size() - text.size()), name);
        };
    } else if (format == MeshFormat::ply) {
        check = [&](std::string_view head, std::uint64_t size) {
            const std::string_view text = detail::without_byte_order_mark(head);
            return detail::check_ply_head(text, size - (head.size() - text.size()), name);
        };
    }
    PMC_TRY_ASSIGN(FileBytes bytes, file.read_all(options.max_bytes, check));
    return MeshFileBytes{format, std::move(bytes), file.info()};
}

Result<MeshContents> read_mesh_contents(const std::filesystem::path& path,
                                        const ReadMeshOptions& options) {
    PMC_TRY_ASSIGN(const MeshFileBytes file, read_mesh_bytes(path, options));
    return parse_mesh_contents(file.bytes.view(), file.format, path.string());
}

Result<Mesh> read_mesh_file(const std::filesystem::path& path, const ReadMeshOptions& options) {
    PMC_TRY_ASSIGN(const MeshFileBytes file, read_mesh_bytes(path, options));
    return parse_mesh(file.bytes.view(), file.format, path.string());
}

std::string format_mesh(const Mesh& mesh, MeshFormat format, const WriteOptions& options) {
    assert(!mesh.face_offsets.empty() && mesh.face_offsets.front() == 0 &&
           mesh.face_offsets.back() == mesh.face_indices.size() && "malformed Mesh offsets");
    switch (format) {
        case MeshFormat::off:
            return detail::format_off(mesh);
        case MeshFormat::obj:
            return detail::format_obj(mesh);
        case MeshFormat::ply:
            return detail::format_ply(mesh, options.ply_encoding);
    }
    return {};
}

NotKept not_written(const Mesh& mesh, MeshFormat format) {
    switch (format) {
        case MeshFormat::off:
            return detail::not_written_off(mesh);
        case MeshFormat::obj:
            return detail::not_written_obj(mesh);
        case MeshFormat::ply:
            return detail::not_written_ply(mesh);
    }
    return {};
}

Status write_mesh_file(const Mesh& mesh, const std::filesystem::path& path,
                       const WriteOptions& options) {
    PMC_TRY_ASSIGN(const MeshFormat format, format_from_path(path));
    return write_file_atomically(path, format_mesh(mesh, format, options));
}

}  // namespace pmc::io

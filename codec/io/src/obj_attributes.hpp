#pragma once
// What an OBJ file says besides its geometry, gathered while obj_format.cpp parses and turned
// into Mesh attributes at the end (mesh_file.hpp states the rules):
// - `vt` and `vn` tables become corner attributes ("vt", "vn") when some face corner uses them,
//   with each corner's row (k_no_row where a corner names none); values as read, as f32.
// - `v x y z r g b` colours become the vertex attribute "v colour" (f32) when every vertex has
//   one.
// - `usemtl`, `g`, `o` and `s` become face label attributes named by the keyword when some face
//   follows one: a face takes the text of the last such statement before it (-1 before the
//   first), labels are the statements' distinct texts in first-seen order (also those of
//   statements no face follows, such as consecutive `o` lines of empty objects).
// - `mtllib` lines are metadata.
// Tables and statements that no face uses stay in the not-kept report.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "not_kept_tally.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::io::detail {

enum class ObjLabel : std::uint8_t { usemtl = 0, g, o, s };
inline constexpr std::array<std::string_view, 4> k_obj_label_keywords = {"usemtl", "g", "o", "s"};
std::optional<ObjLabel> obj_label_of(std::string_view keyword);

class ObjAttributes {
  public:
    // `count`: how many of u v w the line gave (1 to 3).
    void add_texcoord(const std::array<double, 3>& uvw, int count);
    void add_normal(const Vec3d& normal);
    void add_vertex_colour(const Vec3d& rgb);
    void add_label_statement(ObjLabel label, std::string_view text);
    void add_metadata(std::string_view keyword, std::string_view text);

    std::uint64_t texcoord_count() const { return m_texcoords.size() / 3; }
    std::uint64_t normal_count() const { return m_normals.size() / 3; }

    // Face corner number `corner` (its index in face_indices) refers to these rows (k_no_row
    // for none). Called for every corner of every face, in order.
    void add_corner(std::size_t corner, std::uint32_t texcoord, std::uint32_t normal);
    // Face number `face` is complete: it takes the current labels.
    void end_face(std::size_t face);

    // Moves what faces use into `mesh` (whose geometry is complete); notes the rest.
    void finish(Mesh& mesh, NotKeptTally& not_kept);

  private:
    void finish_labels(Mesh& mesh, NotKeptTally& not_kept);

    struct CornerRows {
        bool used = false;
        std::vector<std::uint32_t> rows;  // per corner, from the first corner on once used
        void add(std::size_t corner, std::uint32_t row);
    };
    struct LabelState {
        std::uint64_t statements = 0;
        double current = -1.0;
        std::vector<std::string> labels;
        std::vector<double> values;  // per face, from the first face on once a face has a label
        bool used = false;
    };

    std::vector<double> m_texcoords;  // 3 per row, missing components 0
    int m_texcoord_components = 0;
    std::vector<double> m_normals;
    std::vector<double> m_colours;
    CornerRows m_texcoord_rows;
    CornerRows m_normal_rows;
    std::array<LabelState, 4> m_labels;
    std::vector<MetadataLine> m_metadata;
};

}  // namespace pmc::io::detail

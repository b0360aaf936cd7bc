#pragma once
// Which PLY vertex and face properties become which Mesh attribute (mesh_file.hpp states the
// rules), decided from the header before the body is read, and the comment lines by which pmc's
// PLY writer records what PLY itself has no words for:
//   comment pmc-label <property> <text>      the next label (0, 1, ...) of the integer face
//                                            property <property>, a label attribute
//   comment pmc-corner <property> <meaning> <components>
//                                            the face list <property> holds a corner attribute
//                                            (components values per corner, 0 items for a face
//                                            whose corners have none)
//   comment pmc-metadata <keyword> <text>    a metadata line of another format (OBJ mtllib)
// Every other comment and obj_info line is a metadata line as it is.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ply_header.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::io::detail {

inline constexpr std::string_view k_label_comment = "pmc-label";
inline constexpr std::string_view k_corner_comment = "pmc-corner";
inline constexpr std::string_view k_metadata_comment = "pmc-metadata";

enum class PropertyUse : std::uint8_t { skip, position, indices, value, corner_list };

// What one property of the vertex or face element is: for `value`, component `component` of
// attribute `slot`; for `corner_list`, the whole of attribute `slot`.
struct PropertyRole {
    PropertyUse use = PropertyUse::skip;
    std::uint32_t slot = 0;
    std::uint32_t component = 0;
};

struct PlyAttributePlan {
    std::vector<PropertyRole> vertex;       // one per property of the vertex element
    std::vector<PropertyRole> face;         // one per property of the face element (or none)
    std::vector<MeshAttribute> attributes;  // their shapes; the body reader fills the values
    std::vector<MetadataLine> metadata;
};

// `vertex` and `face` (may be null) with the roles already found (position, indices) marked
// in `plan.vertex` / `plan.face`; `face_values`: whether face properties may become attributes
// (not when triangle strips add faces that have no records).
PlyAttributePlan plan_ply_attributes(const PlyHeader& header, const PlyElement& vertex,
                                     const PlyElement* face, PlyAttributePlan plan,
                                     bool face_values);

}  // namespace pmc::io::detail

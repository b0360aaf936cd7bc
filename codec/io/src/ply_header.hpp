#pragma once
// The PLY header: "ply", a format line, then elements with their properties, up to
// "end_header". Its lines end as the first one does: "\n", "\r\n" or a lone "\r"; blanks are
// spaces or tabs. The header is parsed completely (and sanity-checked against the size of the
// body) before any of the body is touched.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"
#include "pmc/io/mesh_file.hpp"

namespace pmc::io::detail {

enum class PlyType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

// Size in bytes of one binary value.
std::size_t ply_type_size(PlyType type);
bool ply_type_is_integer(PlyType type);
// "char"/"int8", "uchar"/"uint8", ... "double"/"float64"; nullopt for an unknown name.
std::optional<PlyType> ply_type_from_name(std::string_view name);
const char* ply_type_name(PlyType type);  // the classic names: "char", "uchar", ... "double"
// The attribute type (mesh.hpp) of a PLY type, and back: the same eight types.
ScalarType scalar_type_of(PlyType type);
PlyType ply_type_of(ScalarType type);

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::float32;  // the scalar's type, or a list's item type
    bool is_list = false;
    PlyType count_type = PlyType::uint8;  // lists only; always an integer type
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
    std::uint64_t header_line = 0;  // where "element" was declared, for messages

    // Index of the property called `name`, or -1.
    int find(std::string_view property_name) const;
    // Fewest bytes one record can take: in binary, scalars plus list counts (lists may be
    // empty); in ASCII, one character and one separator per value.
    std::size_t min_record_bytes(PlyEncoding encoding) const;
    // Size of every record when the element has no lists, else 0.
    std::size_t fixed_record_bytes() const;
};

struct PlyHeader {
    PlyEncoding encoding = PlyEncoding::ascii;
    std::vector<PlyElement> elements;
    std::size_t body_offset = 0;        // first byte after "end_header\n"
    std::uint64_t body_first_line = 0;  // line number of that byte (ASCII bodies)
    // "comment ..." and "obj_info ..." lines in header order, their text as it is (everything
    // after the keyword and one blank).
    std::vector<MetadataLine> comments;

    const PlyElement* find(std::string_view element_name) const;
};

// Parses the header and checks that the body could hold the declared records (so a header
// claiming 10^15 vertices in a 1 KB file fails here, before anything is allocated).
Result<PlyHeader> parse_ply_header(std::string_view bytes, const std::string& name);

}  // namespace pmc::io::detail

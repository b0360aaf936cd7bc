// The Draco baseline with the mesh's attributes (draco_baseline.hpp says what goes in how).

#include "pmc/storage/draco_baseline.hpp"

#include "draco_baseline_codec.hpp"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <draco/mesh/triangle_soup_mesh_builder.h>
#include <draco/metadata/geometry_metadata.h>

#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace pmc::storage {

namespace {

// Draco's GeometryAttribute holds its component count in an int8_t.
constexpr std::uint32_t k_draco_max_components = 127;
constexpr double k_unit_tolerance = 1e-3;  // as the codec's octahedral test (mesh.hpp)

// One attribute on its way into the builder: its rows packed in the Draco type, the zero row
// last (for corners without one).
struct PlannedAttribute {
    const MeshAttribute* source = nullptr;
    DracoAttributeUse use;
    draco::GeometryAttribute::Type type = draco::GeometryAttribute::GENERIC;
    draco::DataType data_type = draco::DT_FLOAT32;
    std::vector<std::uint8_t> rows;
    std::size_t row_bytes = 0;
    int draco_id = -1;

    const void* row(std::size_t r) const { return rows.data() + r * row_bytes; }
    const void* zero_row() const { return rows.data() + rows.size() - row_bytes; }
};

Error shape_error(const MeshAttribute& attribute, const std::string& problem) {
    return make_error(ErrorCode::invalid_argument,
                      "Draco baseline: attribute '" + attribute.name + "': " + problem);
}

// The rows fit the scope: one per vertex or face, or a corner table whose entries name rows.
Status check_rows(const Mesh& mesh, const MeshAttribute& attribute) {
    if (attribute.components == 0 || attribute.values.size() % attribute.components != 0)
        return shape_error(attribute, std::to_string(attribute.values.size()) +
                                          " values do not make rows of " +
                                          std::to_string(attribute.components) + " components");
    const std::size_t rows = attribute.rows();
    const auto expect_rows = [&](std::size_t wanted, const char* what) -> Status {
        if (rows == wanted)
            return {};
        return shape_error(
            attribute, std::to_string(rows) + " rows for " + std::to_string(wanted) + " " + what);
    };
    switch (attribute.scope) {
        case AttributeScope::vertex:
            return expect_rows(mesh.vertex_count(), "vertices");
        case AttributeScope::face:
            return expect_rows(mesh.face_count(), "faces");
        case AttributeScope::corner:
            break;
    }
    if (attribute.corners.size() != mesh.face_indices.size())
        return shape_error(attribute, std::to_string(attribute.corners.size()) +
                                          " corner entries for " +
                                          std::to_string(mesh.face_indices.size()) + " corners");
    for (std::size_t c = 0; c < attribute.corners.size(); ++c) {
        const std::uint32_t row = attribute.corners[c];
        if (row != MeshAttribute::k_no_row && row >= rows)
            return shape_error(attribute, "corner " + std::to_string(c) + " names row " +
                                              std::to_string(row) + " of " + std::to_string(rows));
    }
    return {};
}

bool is_integer(ScalarType type) {
    return type != ScalarType::f32 && type != ScalarType::f64;
}

draco::DataType draco_type_of(ScalarType type, FloatAttributes floats) {
    switch (type) {
        case ScalarType::i8:
            return draco::DT_INT8;
        case ScalarType::u8:
            return draco::DT_UINT8;
        case ScalarType::i16:
            return draco::DT_INT16;
        case ScalarType::u16:
            return draco::DT_UINT16;
        case ScalarType::i32:
            return draco::DT_INT32;
        case ScalarType::u32:
            return draco::DT_UINT32;
        case ScalarType::f32:
            return draco::DT_FLOAT32;
        case ScalarType::f64:
            // Draco quantizes float32 attributes only.
            return floats == FloatAttributes::exact ? draco::DT_FLOAT64 : draco::DT_FLOAT32;
    }
    return draco::DT_FLOAT32;
}

bool all_unit_rows(const MeshAttribute& attribute) {
    for (std::size_t r = 0; r < attribute.rows(); ++r) {
        double length_squared = 0;
        for (const double component : attribute.row(r))
            length_squared += component * component;
        if (std::abs(std::sqrt(length_squared) - 1.0) > k_unit_tolerance)
            return false;
    }
    return true;
}

draco::GeometryAttribute::Type geometry_type_of(const MeshAttribute& attribute) {
    switch (attribute.meaning) {
        case AttributeMeaning::normal:
            return attribute.components == 3 && all_unit_rows(attribute)
                       ? draco::GeometryAttribute::NORMAL
                       : draco::GeometryAttribute::GENERIC;
        case AttributeMeaning::texcoord:
            return draco::GeometryAttribute::TEX_COORD;
        case AttributeMeaning::colour:
            return draco::GeometryAttribute::COLOR;
        case AttributeMeaning::label:
        case AttributeMeaning::scalar:
            return draco::GeometryAttribute::GENERIC;
    }
    return draco::GeometryAttribute::GENERIC;
}

const char* geometry_type_name(draco::GeometryAttribute::Type type) {
    switch (type) {
        case draco::GeometryAttribute::NORMAL:
            return "NORMAL";
        case draco::GeometryAttribute::TEX_COORD:
            return "TEX_COORD";
        case draco::GeometryAttribute::COLOR:
            return "COLOR";
        default:
            return "GENERIC";
    }
}

template <typename T>
void append_as(double value, std::vector<std::uint8_t>& out) {
    const T typed = static_cast<T>(value);
    const std::size_t at = out.size();
    out.resize(at + sizeof(T));
    std::memcpy(out.data() + at, &typed, sizeof(T));
}

void append_value(double value, draco::DataType type, std::vector<std::uint8_t>& out) {
    switch (type) {
        case draco::DT_INT8:
            return append_as<std::int8_t>(value, out);
        case draco::DT_UINT8:
            return append_as<std::uint8_t>(value, out);
        case draco::DT_INT16:
            return append_as<std::int16_t>(value, out);
        case draco::DT_UINT16:
            return append_as<std::uint16_t>(value, out);
        case draco::DT_INT32:
            return append_as<std::int32_t>(value, out);
        case draco::DT_UINT32:
            return append_as<std::uint32_t>(value, out);
        case draco::DT_FLOAT64:
            return append_as<double>(value, out);
        default:
            return append_as<float>(value, out);
    }
}

PlannedAttribute plan_attribute(const MeshAttribute& attribute,
                                const DracoAttributeOptions& options) {
    PlannedAttribute planned;
    planned.source = &attribute;
    planned.use.name = attribute.name;
    planned.use.meaning = attribute.meaning;
    planned.use.scope = attribute.scope;
    if (attribute.components > k_draco_max_components) {
        planned.use.in_baseline = InBaseline::no;
        planned.use.reason = std::to_string(attribute.components) +
                             " components (a Draco attribute holds at most 127)";
        return planned;
    }
    planned.type = geometry_type_of(attribute);
    planned.data_type = draco_type_of(attribute.type, options.floats);
    planned.use.draco_type = geometry_type_name(planned.type);
    if (!is_integer(attribute.type) && options.floats == FloatAttributes::quantized) {
        planned.use.quantization_bits = planned.type == draco::GeometryAttribute::NORMAL
                                            ? options.normal_bits
                                            : options.attribute_bits;
    }
    for (const double value : attribute.values)
        append_value(value, planned.data_type, planned.rows);
    planned.row_bytes = draco::DataTypeLength(planned.data_type) * attribute.components;
    planned.rows.resize(planned.rows.size() + planned.row_bytes, 0);
    return planned;
}

std::size_t triangle_count(const Mesh& mesh) {
    std::size_t triangles = 0;
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
        triangles += mesh.face_degree(f) >= 3 ? mesh.face_degree(f) - 2 : 0;
    return triangles;
}

// The row a corner (an index into face_indices) of face f takes.
const void* corner_value(const PlannedAttribute& planned, const Mesh& mesh, std::size_t face,
                         std::size_t corner) {
    const MeshAttribute& source = *planned.source;
    switch (source.scope) {
        case AttributeScope::vertex:
            return planned.row(mesh.face_indices[corner]);
        case AttributeScope::face:
            return planned.row(face);
        case AttributeScope::corner:
            break;
    }
    const std::uint32_t row = source.corners[corner];
    return row == MeshAttribute::k_no_row ? planned.zero_row() : planned.row(row);
}

void add_attributes(draco::TriangleSoupMeshBuilder& builder,
                    std::vector<PlannedAttribute>& planned) {
    for (PlannedAttribute& attribute : planned) {
        if (attribute.use.in_baseline == InBaseline::no)
            continue;
        const bool normalized =
            attribute.type == draco::GeometryAttribute::COLOR && is_integer(attribute.source->type);
        attribute.draco_id = builder.AddAttribute(
            attribute.type, static_cast<std::int8_t>(attribute.source->components),
            attribute.data_type, normalized);
    }
}

// Every fan triangle of every face, with each attribute's value at its three corners.
void add_triangles(draco::TriangleSoupMeshBuilder& builder, const Mesh& mesh, int position_id,
                   const std::vector<PlannedAttribute>& planned) {
    std::vector<std::array<float, 3>> positions(mesh.vertex_count());
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        for (int axis = 0; axis < 3; ++axis)
            positions[v][axis] = static_cast<float>(mesh.positions[v][axis]);
    }
    draco::FaceIndex triangle(0);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const std::size_t first = mesh.face_offsets[f];
        for (std::size_t k = 1; k + 1 < mesh.face_degree(f); ++k, ++triangle) {
            const std::size_t corners[3] = {first, first + k, first + k + 1};
            builder.SetAttributeValuesForFace(position_id, triangle,
                                              positions[mesh.face_indices[corners[0]]].data(),
                                              positions[mesh.face_indices[corners[1]]].data(),
                                              positions[mesh.face_indices[corners[2]]].data());
            for (const PlannedAttribute& attribute : planned) {
                if (attribute.draco_id < 0)
                    continue;
                if (attribute.source->scope == AttributeScope::face) {
                    builder.SetPerFaceAttributeValueForFace(attribute.draco_id, triangle,
                                                            attribute.row(f));
                    continue;
                }
                builder.SetAttributeValuesForFace(attribute.draco_id, triangle,
                                                  corner_value(attribute, mesh, f, corners[0]),
                                                  corner_value(attribute, mesh, f, corners[1]),
                                                  corner_value(attribute, mesh, f, corners[2]));
            }
        }
    }
}

// The texts pmc keeps beside the values: metadata lines, attribute names, label texts. The
// geometry's metadata goes first (AddMetadata replaces what attribute metadata made).
void add_metadata(draco::TriangleSoupMeshBuilder& builder, const Mesh& mesh,
                  const std::vector<PlannedAttribute>& planned) {
    if (!mesh.metadata.empty()) {
        auto lines = std::make_unique<draco::GeometryMetadata>();
        for (std::size_t k = 0; k < mesh.metadata.size(); ++k) {
            lines->AddEntryString("line_" + std::to_string(k),
                                  mesh.metadata[k].keyword + " " + mesh.metadata[k].text);
        }
        builder.AddMetadata(std::move(lines));
    }
    for (const PlannedAttribute& attribute : planned) {
        if (attribute.draco_id < 0)
            continue;
        auto entries = std::make_unique<draco::AttributeMetadata>();
        entries->AddEntryString("name", attribute.source->name);
        const std::vector<std::string>& labels = attribute.source->labels;
        for (std::size_t k = 0; k < labels.size(); ++k)
            entries->AddEntryString("label_" + std::to_string(k), labels[k]);
        builder.AddAttributeMetadata(attribute.draco_id, std::move(entries));
    }
}

void set_quantization(draco::Encoder& encoder, const DracoAttributeOptions& options) {
    using Type = draco::GeometryAttribute;
    encoder.SetAttributeQuantization(Type::POSITION, options.position_bits);
    if (options.floats == FloatAttributes::exact)
        return;
    // Draco quantizes float attributes only; integer ones of these types stay exact.
    encoder.SetAttributeQuantization(Type::NORMAL, options.normal_bits);
    for (const Type::Type type : {Type::TEX_COORD, Type::COLOR, Type::GENERIC})
        encoder.SetAttributeQuantization(type, options.attribute_bits);
}

Status check_options(const DracoAttributeOptions& options) {
    PMC_TRY(check_draco_bits(options.position_bits, "Draco quantization bits"));
    PMC_TRY(check_draco_bits(options.attribute_bits, "Draco attribute quantization bits"));
    PMC_TRY(check_draco_bits(options.normal_bits, "Draco normal quantization bits"));
    return check_draco_level(options.compression_level);
}

}  // namespace

Result<DracoAttributeSize> draco_attribute_size(const pmc::Mesh& mesh,
                                                const DracoAttributeOptions& options) {
    PMC_TRY(check_options(options));
    const std::size_t triangles = triangle_count(mesh);
    if (triangles == 0)
        return make_error(ErrorCode::invalid_argument, "Draco baseline of a mesh without faces");
    std::vector<PlannedAttribute> planned;
    for (const MeshAttribute& attribute : mesh.attributes) {
        PMC_TRY(check_rows(mesh, attribute));
        planned.push_back(plan_attribute(attribute, options));
    }

    draco::TriangleSoupMeshBuilder builder;
    builder.Start(static_cast<int>(triangles));
    const int position_id =
        builder.AddAttribute(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32);
    add_attributes(builder, planned);
    add_triangles(builder, mesh, position_id, planned);
    add_metadata(builder, mesh, planned);
    const std::unique_ptr<draco::Mesh> input = builder.Finalize();
    if (!input)
        return make_error(ErrorCode::internal, "Draco's mesh builder failed on the mesh");

    draco::Encoder encoder;
    set_quantization(encoder, options);
    set_draco_level(encoder, options.compression_level);
    PMC_TRY_ASSIGN(DracoCoded coded, encode_and_decode(*input, encoder));
    if (coded.decoded->num_attributes() != input->num_attributes()) {
        return make_error(ErrorCode::internal,
                          "Draco decoded " + std::to_string(coded.decoded->num_attributes()) +
                              " attributes of the " + std::to_string(input->num_attributes()) +
                              " it encoded");
    }
    DracoAttributeSize result;
    result.size = coded.size;
    result.bytes = std::move(coded.bytes);
    for (PlannedAttribute& attribute : planned)
        result.attributes.push_back(std::move(attribute.use));
    return result;
}

}  // namespace pmc::storage

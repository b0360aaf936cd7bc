#include "pmc/storage/draco_baseline.hpp"

#include "draco_baseline_codec.hpp"

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <array>
#include <memory>

namespace pmc::storage {

namespace {

// Positions only, one Draco point per pmc vertex; polygons become triangle fans around their
// first vertex (the triangulation is Draco's input format, not part of what is measured).
std::unique_ptr<draco::Mesh> to_draco(const pmc::Mesh& mesh) {
    auto out = std::make_unique<draco::Mesh>();
    const auto points = static_cast<draco::PointIndex::ValueType>(mesh.vertex_count());
    out->set_num_points(points);
    draco::GeometryAttribute position;
    position.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false,
                  sizeof(float) * 3, 0);
    const int attribute_id = out->AddAttribute(position, true, points);
    draco::PointAttribute* attribute = out->attribute(attribute_id);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        const std::array<float, 3> p = {static_cast<float>(mesh.positions[v][0]),
                                        static_cast<float>(mesh.positions[v][1]),
                                        static_cast<float>(mesh.positions[v][2])};
        attribute->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(v)),
                                     p.data());
    }
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        for (std::size_t k = 1; k + 1 < face.size(); ++k) {
            out->AddFace({draco::PointIndex(face[0]), draco::PointIndex(face[k]),
                          draco::PointIndex(face[k + 1])});
        }
    }
    return out;
}

pmc::Mesh from_draco(const draco::Mesh& mesh) {
    pmc::Mesh out;
    const draco::PointAttribute* position =
        mesh.GetNamedAttribute(draco::GeometryAttribute::POSITION);
    out.positions.resize(mesh.num_points());
    for (std::uint32_t p = 0; p < mesh.num_points(); ++p) {
        std::array<float, 3> value{};
        position->GetMappedValue(draco::PointIndex(p), value.data());
        out.positions[p] = {value[0], value[1], value[2]};
    }
    for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f) {
        const draco::Mesh::Face& face = mesh.face(f);
        out.add_face({face[0].value(), face[1].value(), face[2].value()});
    }
    return out;
}

}  // namespace

Result<DracoSize> draco_compressed_size(const pmc::Mesh& mesh, int quantization_bits,
                                        int compression_level) {
    PMC_TRY_ASSIGN(DracoRoundTrip trip,
                   draco_round_trip(mesh, quantization_bits, compression_level));
    return trip.size;
}

Result<DracoRoundTrip> draco_round_trip(const pmc::Mesh& mesh, int quantization_bits,
                                        int compression_level) {
    PMC_TRY(check_draco_bits(quantization_bits, "Draco quantization bits"));
    PMC_TRY(check_draco_level(compression_level));
    if (mesh.face_count() == 0) {
        return make_error(ErrorCode::invalid_argument, "Draco baseline of a mesh without faces");
    }
    const std::unique_ptr<draco::Mesh> input = to_draco(mesh);
    draco::Encoder encoder;
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, quantization_bits);
    set_draco_level(encoder, compression_level);
    PMC_TRY_ASSIGN(DracoCoded coded, encode_and_decode(*input, encoder));
    DracoRoundTrip trip;
    trip.size = coded.size;
    trip.decoded = from_draco(*coded.decoded);
    return trip;
}

}  // namespace pmc::storage

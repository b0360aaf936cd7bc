#include "bench_rd.hpp"

#include <limits>

#include "bench_measure.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/parallel/tbb_concurrency.hpp"

namespace pmc::cli {
namespace {

std::optional<std::string> measure_lods(const Mesh& mesh, const RdOptions& options, RdRow& row) {
    codec::EncodeOptions encode_options;
    encode_options.bits = options.bits;
    encode_options.error_driven_decimation = !options.plain_decimation;
    encode_options.concurrency = &parallel::tbb_concurrency();
    Result<codec::Encoded> encoded = codec::encode(mesh, encode_options);
    if (!encoded.ok())
        return describe_failure("pmc encode", encoded.error());
    codec::DistanceOptions surface{options.samples, codec::Triangulation::surface};
    codec::DistanceOptions fan{options.samples, codec::Triangulation::fan};
    const codec::StreamInfo& info = encoded->info;
    for (std::size_t k = 0; k < info.lods.size(); ++k) {
        codec::DecodeLimits limits;
        limits.max_lod = static_cast<std::uint32_t>(k);
        const Result<codec::Decoded> decoded = codec::decode(encoded->bytes, limits);
        if (!decoded.ok())
            return describe_failure("pmc decode of LOD " + std::to_string(k), decoded.error());
        RdLod lod;
        lod.bytes = info.lods[k].byte_end;
        lod.vertices = info.lods[k].vertices;
        lod.faces = info.lods[k].faces;
        lod.surface = codec::surface_distance(mesh, decoded->mesh, surface);
        lod.fan = codec::surface_distance(mesh, decoded->mesh, fan);
        row.lods.push_back(lod);
    }
    return std::nullopt;
}

void choose_budgets(RdRow& row) {
    for (const double share : k_rd_budgets) {
        RdBudget budget;
        budget.share = share;
        budget.bytes =
            static_cast<std::uint64_t>(share * static_cast<double>(row.one_file_bytes()));
        for (std::size_t k = 0; k < row.lods.size(); ++k) {
            if (row.lods[k].bytes <= budget.bytes) {
                budget.lod = k;
                budget.pmc_rms = row.lods[k].surface.rms;
            }
        }
        for (std::size_t r = 0; r < row.ladder.size(); ++r) {
            const LadderRung& rung = row.ladder[r];
            if (rung.bytes <= budget.bytes &&
                (!budget.rung || rung.distance.rms < budget.rung_rms)) {
                budget.rung = r;
                budget.rung_rms = rung.distance.rms;
            }
        }
        row.budgets.push_back(budget);
    }
}

}  // namespace

std::optional<double> RdBudget::ratio() const {
    if (!rung)
        return std::nullopt;
    if (!lod)
        return std::numeric_limits<double>::infinity();
    if (rung_rms == 0)
        return pmc_rms == 0 ? 1.0 : std::numeric_limits<double>::infinity();
    return pmc_rms / rung_rms;
}

RdRow measure_rd(const std::filesystem::path& path, const std::string& label,
                 const RdOptions& options) {
    RdRow row;
    row.path = path;
    row.label = label;
    Result<Mesh> mesh = io::read_mesh_file(path);
    if (!mesh.ok()) {
        row.error = describe_failure("read", mesh.error());
        return row;
    }
    // Geometry against geometry: the ladder's Draco files hold positions alone, so pmc's
    // stream leaves the file's attributes out too (pmc bench compares them with Draco's).
    row.attributes_left_out = mesh->attributes.size();
    mesh->attributes.clear();
    mesh->metadata.clear();
    row.vertices = mesh->vertex_count();
    row.faces = mesh->face_count();
    if ((row.error = measure_lods(*mesh, options, row)))
        return row;
    Result<std::vector<LadderRung>> ladder = build_ladder(
        *mesh, options.bits, k_rd_draco_level, {options.samples, codec::Triangulation::surface});
    if (!ladder.ok()) {
        row.error = describe_failure("ladder", ladder.error());
        return row;
    }
    row.ladder = std::move(ladder).value();
    choose_budgets(row);
    return row;
}

}  // namespace pmc::cli

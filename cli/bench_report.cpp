#include "bench_report.hpp"

#include "bench_table.hpp"
#include "json_writer.hpp"
#include "pmc/codec/attribute_names.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace pmc::cli {

namespace {

double bits_per_vertex(double bits, std::uint64_t vertices) {
    return vertices == 0 ? 0.0 : bits / static_cast<double>(vertices);
}

double bytes_per_vertex_in_bits(std::uint64_t bytes, std::uint64_t vertices) {
    return bits_per_vertex(8.0 * static_cast<double>(bytes), vertices);
}

double base_bits_per_vertex(const BenchRow& row) {
    return bytes_per_vertex_in_bits(row.pmc.stats.header_bytes + row.pmc.stats.base_mesh_bytes,
                                    row.vertices);
}

std::string fixed(double value, int decimals) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

// Milliseconds with three significant digits or more.
std::string milliseconds(double seconds) {
    const double ms = seconds * 1000.0;
    return fixed(ms, ms < 10.0 ? 2 : ms < 100.0 ? 1 : 0);
}

enum class MeshClass { all, polygon, triangle, attributes };

bool belongs(const BenchRow& row, MeshClass mesh_class) {
    switch (mesh_class) {
        case MeshClass::all:
            return true;
        case MeshClass::polygon:
            return row.polygonal();
        case MeshClass::triangle:
            return !row.polygonal();
        case MeshClass::attributes:
            return row.with_attributes.has_value();
    }
    return false;
}

RatioMedian ratio_median(const std::vector<BenchRow>& rows, MeshClass mesh_class) {
    std::vector<double> ratios;
    for (const BenchRow& row : rows) {
        if (!row.error && belongs(row, mesh_class))
            ratios.push_back(mesh_class == MeshClass::attributes ? row.attribute_ratio()
                                                                 : row.ratio());
    }
    RatioMedian result;
    result.meshes = ratios.size();
    if (!ratios.empty())
        result.ratio = median(std::move(ratios));
    return result;
}

// --- Text ------------------------------------------------------------------------------------

std::vector<TableColumn> text_columns() {
    std::vector<TableColumn> columns = {{"", "mesh", Align::left},
                                        {"", "V", Align::right},
                                        {"", "F", Align::right},
                                        {"", "LODs", Align::right}};
    const char* pmc_headers[] = {"bytes", "conn",   "geom",  "base",
                                 "bpv",   "enc ms", "nd ms", "dec ms"};
    for (const char* header : pmc_headers)
        columns.push_back({"pmc (bpv: conn geom base total)", header, Align::right});
    for (const int level : k_bench_draco_levels) {
        const std::string group = "draco level " + std::to_string(level);
        for (const char* header : {"bytes", "bpv", "enc ms", "dec ms"})
            columns.push_back({group, header, Align::right});
    }
    for (const char* header : {"flags B", "bytes", "bpv"})
        columns.push_back({"draco+polygons", header, Align::right});
    columns.push_back({"", "pmc/draco", Align::right});
    columns.push_back({"", "face degrees", Align::left});
    return columns;
}

std::vector<std::string> text_cells(const BenchRow& row) {
    const std::uint64_t v = row.vertices;
    std::vector<std::string> cells = {row.label, std::to_string(v), std::to_string(row.faces),
                                      std::to_string(row.pmc.lods)};
    cells.push_back(std::to_string(row.pmc.bytes));
    cells.push_back(
        fixed(bits_per_vertex(static_cast<double>(row.pmc.stats.connectivity_bits), v), 2));
    cells.push_back(fixed(bits_per_vertex(static_cast<double>(row.pmc.stats.geometry_bits), v), 2));
    cells.push_back(fixed(base_bits_per_vertex(row), 2));
    cells.push_back(fixed(bytes_per_vertex_in_bits(row.pmc.bytes, v), 2));
    cells.push_back(milliseconds(row.pmc.encode_seconds));
    cells.push_back(milliseconds(row.pmc.encode_seconds_without_distortion));
    cells.push_back(milliseconds(row.pmc.decode_seconds));
    for (const DracoMeasure& draco : row.draco) {
        cells.push_back(std::to_string(draco.bytes));
        cells.push_back(fixed(bytes_per_vertex_in_bits(draco.bytes, v), 2));
        cells.push_back(milliseconds(draco.encode_seconds));
        cells.push_back(milliseconds(draco.decode_seconds));
    }
    cells.push_back(std::to_string(row.polygon_restore_bytes));
    cells.push_back(std::to_string(row.draco_with_polygons_bytes()));
    cells.push_back(fixed(bytes_per_vertex_in_bits(row.draco_with_polygons_bytes(), v), 2));
    cells.push_back(fixed(row.ratio(), 3));
    cells.push_back(format_face_degrees(row));
    return cells;
}

void add_text_row(TextTable& table, const BenchRow& row) {
    if (!row.error) {
        table.add_row(text_cells(row));
        return;
    }
    std::vector<std::string> cells = {row.label};
    if (row.read) {
        cells.push_back(std::to_string(row.vertices));
        cells.push_back(std::to_string(row.faces));
    }
    table.add_note_row(std::move(cells), "error: " + *row.error);
}

std::string ratio_line(const char* name, const RatioMedian& median) {
    std::string line = std::string("  ") + name;
    line.resize(20, ' ');
    std::string ratio = median.ratio ? fixed(*median.ratio, 3) : std::string("n/a");
    ratio.resize(7, ' ');
    return line + ratio + "(" + std::to_string(median.meshes) +
           (median.meshes == 1 ? " mesh)\n" : " meshes)\n");
}

// --- Text: meshes with attributes --------------------------------------------------------------

std::vector<TableColumn> attribute_columns() {
    std::vector<TableColumn> columns = {{"", "mesh", Align::left}, {"", "attrs", Align::right}};
    for (const char* header : {"bytes", "attr B", "attr %", "seams", "enc ms", "dec ms"})
        columns.push_back({"pmc with attributes", header, Align::right});
    const std::string draco = "draco level " + std::to_string(k_bench_reference_draco_level);
    for (const char* header : {"bytes", "+polygons", "enc ms", "dec ms"})
        columns.push_back({draco + " with attributes", header, Align::right});
    columns.push_back({"", "pmc/draco", Align::right});
    columns.push_back({"", "not in draco", Align::left});
    return columns;
}

std::string not_in_draco(const AttributeMeasure& measure) {
    std::string names;
    for (const storage::DracoAttributeUse& use : measure.in_draco) {
        if (use.in_baseline == storage::InBaseline::no)
            names += (names.empty() ? "" : "; ") + use.name + ": " + use.reason;
    }
    return names.empty() ? "-" : names;
}

std::vector<std::string> attribute_cells(const BenchRow& row) {
    const AttributeMeasure& measure = *row.with_attributes;
    const std::uint64_t attribute_bytes = measure.pmc.stats.attribute_bytes;
    const double share = measure.pmc.bytes == 0 ? 0.0
                                                : 100.0 * static_cast<double>(attribute_bytes) /
                                                      static_cast<double>(measure.pmc.bytes);
    return {row.label,
            std::to_string(row.attribute_count),
            std::to_string(measure.pmc.bytes),
            std::to_string(attribute_bytes),
            fixed(share, 1),
            std::to_string(measure.pmc.stats.seam_edges),
            milliseconds(measure.pmc.encode_seconds),
            milliseconds(measure.pmc.decode_seconds),
            std::to_string(measure.draco.bytes),
            std::to_string(row.draco_attributes_with_polygons_bytes()),
            milliseconds(measure.draco.encode_seconds),
            milliseconds(measure.draco.decode_seconds),
            fixed(row.attribute_ratio(), 3),
            not_in_draco(measure)};
}

// Nothing when no mesh has attributes (a positions-only bench prints what it always did).
void write_attribute_table(std::ostream& out, const std::vector<BenchRow>& rows,
                           const BenchOptions& options) {
    TextTable table(attribute_columns());
    for (const BenchRow& row : rows) {
        if (!row.error && row.with_attributes)
            table.add_row(attribute_cells(row));
    }
    if (!std::any_of(rows.begin(), rows.end(),
                     [](const BenchRow& row) { return !row.error && row.with_attributes; }))
        return;
    out << "\nmeshes with attributes (";
    if (options.attributes.exact)
        out << "float attributes exact";
    else
        out << "float attributes " << options.attributes.attribute_bits << " bits, normals "
            << options.attributes.normal_bits << " bits";
    out << "; the table above measured them without their attributes):\n";
    table.print(out);
    out << "attr B: the attributes' share of pmc's stream; seams: edges cut only because an "
           "attribute changes across them;\n"
           "+polygons: Draco's bytes plus the polygons' added-edge flags, as above. pmc/draco = "
           "pmc bytes / +polygons bytes.\n";
}

void write_text_legend(std::ostream& out) {
    out << "bpv: bits per vertex. conn: information content of the connectivity symbols over "
           "all LOD chunks; geom: the rest of the chunks' coded size (residuals, each chunk's "
           "coder flush);\n"
           "base: stream header, LOD table and base mesh; bpv = 8 * bytes / V. nd ms: the "
           "encode without the per-LOD distortion measurement (pmc encode --no-distortion).\n"
           "draco+polygons: Draco level "
        << k_bench_reference_draco_level
        << " plus the Shannon entropy (rounded up to bytes) of the fan triangulation's "
           "added-edge flags,\n"
           "one per interior edge (paper, Table 1); 0 for triangle meshes. pmc/draco = pmc "
           "bytes / draco+polygons bytes.\n";
}

// --- JSON ------------------------------------------------------------------------------------

void write_json_pmc(JsonWriter& json, const BenchRow& row) {
    const std::uint64_t v = row.vertices;
    json.key("pmc");
    json.begin_object();
    json.field("lods", row.pmc.lods);
    json.field("bytes", row.pmc.bytes);
    json.field("header_bytes", row.pmc.stats.header_bytes);
    json.field("base_mesh_bytes", row.pmc.stats.base_mesh_bytes);
    json.field("connectivity_bits", row.pmc.stats.connectivity_bits);
    json.field("geometry_bits", row.pmc.stats.geometry_bits);
    json.key("bpv");
    json.begin_object();
    json.field("connectivity",
               bits_per_vertex(static_cast<double>(row.pmc.stats.connectivity_bits), v));
    json.field("geometry", bits_per_vertex(static_cast<double>(row.pmc.stats.geometry_bits), v));
    json.field("base", base_bits_per_vertex(row));
    json.field("total", bytes_per_vertex_in_bits(row.pmc.bytes, v));
    json.end_object();
    json.field("encode_seconds", row.pmc.encode_seconds);
    json.field("encode_seconds_without_distortion", row.pmc.encode_seconds_without_distortion);
    json.field("encode_cpu_seconds", row.pmc.encode_cpu_seconds);
    json.field("encode_cpu_seconds_without_distortion",
               row.pmc.encode_cpu_seconds_without_distortion);
    json.field("bytes_without_distortion", row.pmc.bytes_without_distortion);
    json.field("decode_seconds", row.pmc.decode_seconds);
    json.key("restore");
    json.begin_object();
    json.field("bytes", row.pmc.stats.restore_bytes);
    json.field("stitch_bytes", row.pmc.stats.stitch_bytes);
    json.field("exact_bytes", row.pmc.stats.exact_bytes);
    json.field("stitched_vertices", row.pmc.stats.stitched_vertices);
    json.field("cut_edges", row.pmc.stats.cut_edges);
    json.field("loose_faces", row.pmc.stats.loose_faces);
    json.field("share", row.pmc.bytes == 0 ? 0.0
                                           : static_cast<double>(row.pmc.stats.restore_bytes) /
                                                 static_cast<double>(row.pmc.bytes));
    json.end_object();
    json.end_object();
}

void write_json_draco_fields(JsonWriter& json, const DracoMeasure& draco, std::uint64_t vertices) {
    json.field("level", draco.level);
    json.field("bytes", draco.bytes);
    json.field("bpv", bytes_per_vertex_in_bits(draco.bytes, vertices));
    json.field("encode_seconds", draco.encode_seconds);
    json.field("decode_seconds", draco.decode_seconds);
}

void write_json_draco(JsonWriter& json, const BenchRow& row) {
    json.key("draco");
    json.begin_array();
    for (const DracoMeasure& draco : row.draco) {
        json.begin_object();
        write_json_draco_fields(json, draco, row.vertices);
        json.end_object();
    }
    json.end_array();
}

void write_json_polygons(JsonWriter& json, const BenchRow& row) {
    json.key("polygon_restore");
    json.begin_object();
    json.field("method", "added_edge_flag_entropy");
    json.field("interior_edges", row.added_edges.interior_edges);
    json.field("added_edges", row.added_edges.added_edges);
    json.field("entropy_bits", boolean_sequence_entropy_bits(row.added_edges.added_edges,
                                                             row.added_edges.interior_edges));
    json.field("bytes", row.polygon_restore_bytes);
    json.end_object();
}

void write_json_shape(JsonWriter& json, const BenchRow& row) {
    json.field("vertices", row.vertices);
    json.field("faces", row.faces);
    json.key("face_degrees");
    json.begin_object();
    for (const auto& [degree, count] : row.face_degrees)
        json.field(std::to_string(degree), count);
    json.end_object();
    json.field("polygonal", row.polygonal());
}

void write_json_draco_uses(JsonWriter& json, const AttributeMeasure& measure) {
    json.key("in_draco");
    json.begin_array();
    for (const storage::DracoAttributeUse& use : measure.in_draco) {
        json.begin_object();
        json.field("name", use.name);
        json.field("meaning", codec::meaning_name(use.meaning));
        json.field("scope", codec::scope_name(use.scope));
        json.field("in_baseline", use.in_baseline == storage::InBaseline::yes);
        json.field("draco_type", use.draco_type);
        json.field("quantization_bits", use.quantization_bits);
        json.field("reason", use.reason);
        json.end_object();
    }
    json.end_array();
}

void write_json_attributes(JsonWriter& json, const BenchRow& row) {
    json.key("attributes");
    if (!row.with_attributes) {
        json.null();
        return;
    }
    const AttributeMeasure& measure = *row.with_attributes;
    json.begin_object();
    json.field("count", static_cast<std::uint64_t>(row.attribute_count));
    json.key("pmc");
    json.begin_object();
    json.field("bytes", measure.pmc.bytes);
    json.field("attribute_bytes", measure.pmc.stats.attribute_bytes);
    json.field("seam_edges", measure.pmc.stats.seam_edges);
    json.field("bpv", bytes_per_vertex_in_bits(measure.pmc.bytes, row.vertices));
    json.field("encode_seconds", measure.pmc.encode_seconds);
    json.field("decode_seconds", measure.pmc.decode_seconds);
    json.end_object();
    json.key("draco");
    json.begin_object();
    write_json_draco_fields(json, measure.draco, row.vertices);
    write_json_draco_uses(json, measure);
    json.end_object();
    json.field("draco_polygons_bytes", row.draco_attributes_with_polygons_bytes());
    json.field("ratio", row.attribute_ratio());
    json.end_object();
}

void write_json_row(JsonWriter& json, const BenchRow& row) {
    json.begin_object();
    json.field("path", row.path.string());
    json.field("label", row.label);
    json.key("error");
    if (row.error)
        json.value(*row.error);
    else
        json.null();
    if (row.read)
        write_json_shape(json, row);
    if (!row.error) {
        write_json_pmc(json, row);
        write_json_draco(json, row);
        write_json_polygons(json, row);
        json.field("draco_polygons_bytes", row.draco_with_polygons_bytes());
        json.field("draco_polygons_bpv",
                   bytes_per_vertex_in_bits(row.draco_with_polygons_bytes(), row.vertices));
        json.field("ratio", row.ratio());
        write_json_attributes(json, row);
    }
    json.end_object();
}

void write_json_median(JsonWriter& json, const char* name, const RatioMedian& median) {
    json.key(name);
    json.begin_object();
    json.field("meshes", static_cast<std::uint64_t>(median.meshes));
    json.key("median_ratio");
    if (median.ratio)
        json.value(*median.ratio);
    else
        json.null();
    json.end_object();
}

void write_json_time_ratio(JsonWriter& json, const char* name, const TimeRatio& ratio) {
    json.key(name);
    json.begin_object();
    json.key("median");
    if (ratio.median)
        json.value(*ratio.median);
    else
        json.null();
    json.field("max", ratio.max);
    json.field("max_mesh", ratio.max_mesh);
    json.end_object();
}

void write_json_summary(JsonWriter& json, const BenchSummary& summary,
                        const BenchOptions& options) {
    json.key("summary");
    json.begin_object();
    json.field("bits", options.bits);
    json.field("attribute_bits", options.attributes.attribute_bits);
    json.field("normal_bits", options.attributes.normal_bits);
    json.field("exact_attributes", options.attributes.exact);
    json.field("runs", options.runs);
    json.field("meshes", static_cast<std::uint64_t>(summary.meshes));
    json.field("failed", static_cast<std::uint64_t>(summary.failed));
    json.field("reference_draco_level", k_bench_reference_draco_level);
    json.field("polygon_restore_method", "added_edge_flag_entropy");
    write_json_median(json, "all", summary.all);
    write_json_median(json, "polygon", summary.polygon);
    write_json_median(json, "triangle", summary.triangle);
    write_json_median(json, "attributes", summary.attributes);
    write_json_time_ratio(json, "distortion_cost", summary.distortion_cost);
    write_json_time_ratio(json, "distortion_cpu_cost", summary.distortion_cpu_cost);
    json.end_object();
}

}  // namespace

std::string format_face_degrees(const BenchRow& row) {
    std::string text;
    for (const auto& [degree, count] : row.face_degrees) {
        if (!text.empty())
            text += ' ';
        text += std::to_string(degree) + ':' + std::to_string(count);
    }
    return text;
}

// row.pmc.*with / row.pmc.*without over the rows that measured both.
TimeRatio time_ratio(const std::vector<BenchRow>& rows, double PmcMeasure::*with,
                     double PmcMeasure::*without) {
    TimeRatio ratio;
    std::vector<double> values;
    for (const BenchRow& row : rows) {
        if (row.error || !(row.pmc.*without > 0))
            continue;
        const double value = row.pmc.*with / row.pmc.*without;
        values.push_back(value);
        if (value > ratio.max) {
            ratio.max = value;
            ratio.max_mesh = row.label;
        }
    }
    if (!values.empty())
        ratio.median = median(std::move(values));
    return ratio;
}

BenchSummary summarize(const std::vector<BenchRow>& rows) {
    BenchSummary summary;
    summary.meshes = rows.size();
    for (const BenchRow& row : rows)
        summary.failed += row.error ? 1 : 0;
    summary.all = ratio_median(rows, MeshClass::all);
    summary.polygon = ratio_median(rows, MeshClass::polygon);
    summary.triangle = ratio_median(rows, MeshClass::triangle);
    summary.attributes = ratio_median(rows, MeshClass::attributes);
    summary.distortion_cost = time_ratio(rows, &PmcMeasure::encode_seconds,
                                         &PmcMeasure::encode_seconds_without_distortion);
    summary.distortion_cpu_cost = time_ratio(rows, &PmcMeasure::encode_cpu_seconds,
                                             &PmcMeasure::encode_cpu_seconds_without_distortion);
    return summary;
}

void write_bench_text(std::ostream& out, const std::vector<BenchRow>& rows,
                      const BenchSummary& summary, const BenchOptions& options) {
    TextTable table(text_columns());
    for (const BenchRow& row : rows)
        add_text_row(table, row);
    table.print(out);
    out << '\n';
    write_text_legend(out);
    write_attribute_table(out, rows, options);
    out << '\n'
        << summary.meshes << " meshes at " << options.bits << " bits, times are medians of "
        << options.runs << (options.runs == 1 ? " run" : " runs") << "; " << summary.failed
        << " failed\n"
        << "median pmc/draco (level " << k_bench_reference_draco_level << ", polygons restored):\n"
        << ratio_line("all meshes", summary.all) << ratio_line("polygon meshes", summary.polygon)
        << ratio_line("triangle meshes", summary.triangle);
    const auto ratio_text = [](const TimeRatio& ratio) {
        return "median " + fixed(*ratio.median, 2) + ", largest " + fixed(ratio.max, 2) + " (" +
               ratio.max_mesh + ")";
    };
    if (summary.distortion_cost.median) {
        out << "pmc encode time with the distortion measurement / without: "
            << ratio_text(summary.distortion_cost) << "\n";
    }
    if (summary.distortion_cpu_cost.median) {
        out << "pmc encode CPU time (all threads) with the distortion measurement / without: "
            << ratio_text(summary.distortion_cpu_cost) << "\n";
    }
    if (summary.attributes.meshes > 0) {
        out << "median pmc/draco with attributes (level " << k_bench_reference_draco_level
            << ", same attributes and quantization, polygons restored):\n"
            << ratio_line("attribute meshes", summary.attributes);
    }
}

void write_bench_json(std::ostream& out, const std::vector<BenchRow>& rows,
                      const BenchSummary& summary, const BenchOptions& options) {
    JsonWriter json(out);
    json.begin_object();
    json.key("meshes");
    json.begin_array();
    for (const BenchRow& row : rows)
        write_json_row(json, row);
    json.end_array();
    write_json_summary(json, summary, options);
    json.end_object();
    out << '\n';
}

}  // namespace pmc::cli

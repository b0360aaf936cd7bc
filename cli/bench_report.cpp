#include "bench_report.hpp"

#include "bench_table.hpp"
#include "json_writer.hpp"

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

enum class MeshClass { all, polygon, triangle };

bool belongs(const BenchRow& row, MeshClass mesh_class) {
    switch (mesh_class) {
        case MeshClass::all:
            return true;
        case MeshClass::polygon:
            return row.polygonal();
        case MeshClass::triangle:
            return !row.polygonal();
    }
    return false;
}

RatioMedian ratio_median(const std::vector<BenchRow>& rows, MeshClass mesh_class) {
    std::vector<double> ratios;
    for (const BenchRow& row : rows) {
        if (!row.error && belongs(row, mesh_class))
            ratios.push_back(row.ratio());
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
    const char* pmc_headers[] = {"bytes", "conn", "geom", "base", "bpv", "enc ms", "dec ms"};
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

void write_text_legend(std::ostream& out) {
    out << "bpv: bits per vertex. conn: information content of the connectivity symbols over "
           "all LOD chunks; geom: the rest of the chunks' coded size (residuals, each chunk's "
           "coder flush);\n"
           "base: stream header, LOD table and base mesh; bpv = 8 * bytes / V.\n"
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

void write_json_draco(JsonWriter& json, const BenchRow& row) {
    json.key("draco");
    json.begin_array();
    for (const DracoMeasure& draco : row.draco) {
        json.begin_object();
        json.field("level", draco.level);
        json.field("bytes", draco.bytes);
        json.field("bpv", bytes_per_vertex_in_bits(draco.bytes, row.vertices));
        json.field("encode_seconds", draco.encode_seconds);
        json.field("decode_seconds", draco.decode_seconds);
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

void write_json_summary(JsonWriter& json, const BenchSummary& summary,
                        const BenchOptions& options) {
    json.key("summary");
    json.begin_object();
    json.field("bits", options.bits);
    json.field("runs", options.runs);
    json.field("meshes", static_cast<std::uint64_t>(summary.meshes));
    json.field("failed", static_cast<std::uint64_t>(summary.failed));
    json.field("reference_draco_level", k_bench_reference_draco_level);
    json.field("polygon_restore_method", "added_edge_flag_entropy");
    write_json_median(json, "all", summary.all);
    write_json_median(json, "polygon", summary.polygon);
    write_json_median(json, "triangle", summary.triangle);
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

BenchSummary summarize(const std::vector<BenchRow>& rows) {
    BenchSummary summary;
    summary.meshes = rows.size();
    for (const BenchRow& row : rows)
        summary.failed += row.error ? 1 : 0;
    summary.all = ratio_median(rows, MeshClass::all);
    summary.polygon = ratio_median(rows, MeshClass::polygon);
    summary.triangle = ratio_median(rows, MeshClass::triangle);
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
    out << '\n'
        << summary.meshes << " meshes at " << options.bits << " bits, times are medians of "
        << options.runs << (options.runs == 1 ? " run" : " runs") << "; " << summary.failed
        << " failed\n"
        << "median pmc/draco (level " << k_bench_reference_draco_level << ", polygons restored):\n"
        << ratio_line("all meshes", summary.all) << ratio_line("polygon meshes", summary.polygon)
        << ratio_line("triangle meshes", summary.triangle);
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

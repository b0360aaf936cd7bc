#include "bench_rd_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "bench_measure.hpp"
#include "bench_table.hpp"
#include "json_writer.hpp"

namespace pmc::cli {
namespace {

std::string format(const char* pattern, double value) {
    char text[64];
    std::snprintf(text, sizeof text, pattern, value);
    return text;
}

std::string budget_header(double share) {
    return format("%g%%", 100.0 * share);
}

// "-": no pmc LOD fits; "n/a": no rung fits; "inf": the rung is exact and pmc is not.
std::string ratio_cell(const RdBudget& budget) {
    if (!budget.rung)
        return "n/a";
    if (!budget.lod)
        return "-";
    const double ratio = *budget.ratio();
    return std::isinf(ratio) ? "inf" : format("%.2f", ratio);
}

struct BudgetSummary {
    std::vector<double> ratios;  // finite or not, for the budgets where a rung fits
    std::size_t at_most_one = 0;
};

std::vector<BudgetSummary> summarize_budgets(const std::vector<RdRow>& rows) {
    std::vector<BudgetSummary> out(std::size(k_rd_budgets));
    for (const RdRow& row : rows) {
        if (row.error)
            continue;
        for (std::size_t b = 0; b < row.budgets.size(); ++b) {
            const std::optional<double> ratio = row.budgets[b].ratio();
            if (!ratio)
                continue;
            out[b].ratios.push_back(*ratio);
            out[b].at_most_one += *ratio <= 1.0;
        }
    }
    return out;
}

void write_json_distance(JsonWriter& json, const char* name, const codec::SurfaceDistance& d) {
    json.key(name);
    json.begin_object();
    json.field("rms", d.rms);
    json.field("hausdorff", d.hausdorff);
    json.end_object();
}

void write_json_row(JsonWriter& json, const RdRow& row) {
    json.begin_object();
    json.field("mesh", row.label);
    if (row.error)
        json.field("error", *row.error);
    json.field("vertices", row.vertices);
    json.field("faces", row.faces);
    json.field("draco_one_file_bytes", row.one_file_bytes());
    json.field("attributes_left_out", std::uint64_t{row.attributes_left_out});
    json.key("lods");
    json.begin_array();
    for (const RdLod& lod : row.lods) {
        json.begin_object();
        json.field("bytes", lod.bytes);
        json.field("vertices", lod.vertices);
        json.field("faces", lod.faces);
        write_json_distance(json, "surface", lod.surface);
        write_json_distance(json, "fan", lod.fan);
        if (lod.stored)
            write_json_distance(json, "stored", *lod.stored);
        json.end_object();
    }
    json.end_array();
    json.key("ladder");
    json.begin_array();
    for (const LadderRung& rung : row.ladder) {
        json.begin_object();
        json.field("fraction", rung.fraction);
        json.field("bytes", rung.bytes);
        json.field("vertices", rung.vertices);
        json.field("faces", rung.faces);
        json.field("rms", rung.distance.rms);
        json.field("hausdorff", rung.distance.hausdorff);
        json.end_object();
    }
    json.end_array();
    json.key("budgets");
    json.begin_array();
    for (const RdBudget& budget : row.budgets) {
        json.begin_object();
        json.field("share", budget.share);
        json.field("bytes", budget.bytes);
        json.key("lod");
        budget.lod ? json.value(static_cast<std::uint64_t>(*budget.lod)) : json.null();
        json.key("rung");
        budget.rung ? json.value(static_cast<std::uint64_t>(*budget.rung)) : json.null();
        json.key("ratio");
        const std::optional<double> ratio = budget.ratio();
        ratio ? json.value(*ratio) : json.null();
        json.end_object();
    }
    json.end_array();
    json.end_object();
}

// --- SVG -------------------------------------------------------------------------------------

struct PlotFrame {
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // log10 ranges
    static constexpr double width = 640, height = 440, left = 70, right = 170, top = 30,
                            bottom = 50;
    double x(double bytes) const {
        return left + (std::log10(bytes) - x0) / (x1 - x0) * (width - left - right);
    }
    double y(double rms) const {
        return top + (y1 - std::log10(rms)) / (y1 - y0) * (height - top - bottom);
    }
};

PlotFrame frame_for(const RdRow& row) {
    double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
    double ymin = xmin, ymax = -xmin;
    auto include = [&](std::uint64_t bytes, double rms) {
        if (bytes == 0 || !(rms > 0) || std::isinf(rms))
            return;
        xmin = std::min(xmin, std::log10(double(bytes)));
        xmax = std::max(xmax, std::log10(double(bytes)));
        ymin = std::min(ymin, std::log10(rms));
        ymax = std::max(ymax, std::log10(rms));
    };
    for (const RdLod& lod : row.lods) {
        include(lod.bytes, lod.surface.rms);
        include(lod.bytes, lod.fan.rms);
    }
    for (const LadderRung& rung : row.ladder)
        include(rung.bytes, rung.distance.rms);
    PlotFrame frame;
    if (xmin > xmax)
        return frame;
    frame.x0 = std::floor(xmin);
    frame.x1 = std::max(std::ceil(xmax), frame.x0 + 1);
    frame.y0 = std::floor(ymin);
    frame.y1 = std::max(std::ceil(ymax), frame.y0 + 1);
    return frame;
}

void svg_axes(std::ostream& out, const PlotFrame& f) {
    const double x_end = f.width - f.right, y_end = f.height - f.bottom;
    out << "<rect x='" << f.left << "' y='" << f.top << "' width='" << x_end - f.left
        << "' height='" << y_end - f.top << "' fill='none' stroke='#444'/>\n";
    for (double e = f.x0; e <= f.x1; e += 1) {
        const double x = f.left + (e - f.x0) / (f.x1 - f.x0) * (x_end - f.left);
        out << "<line x1='" << x << "' y1='" << f.top << "' x2='" << x << "' y2='" << y_end
            << "' stroke='#ddd'/><text x='" << x << "' y='" << y_end + 18
            << "' text-anchor='middle' font-size='12'>1e" << e << "</text>\n";
    }
    for (double e = f.y0; e <= f.y1; e += 1) {
        const double y = f.top + (f.y1 - e) / (f.y1 - f.y0) * (y_end - f.top);
        out << "<line x1='" << f.left << "' y1='" << y << "' x2='" << x_end << "' y2='" << y
            << "' stroke='#ddd'/><text x='" << f.left - 6 << "' y='" << y + 4
            << "' text-anchor='end' font-size='12'>1e" << e << "</text>\n";
    }
    out << "<text x='" << (f.left + x_end) / 2 << "' y='" << f.height - 10
        << "' text-anchor='middle' font-size='13'>bytes</text>\n"
        << "<text x='16' y='" << (f.top + y_end) / 2 << "' font-size='13' transform='rotate(-90 16 "
        << (f.top + y_end) / 2 << ")' text-anchor='middle'>RMS / bbox diagonal</text>\n";
}

template <typename Points>
void svg_series(std::ostream& out, const PlotFrame& f, const Points& points, const char* colour,
                const char* dash, const char* label, int index) {
    out << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.5'" << dash
        << " points='";
    for (const auto& [bytes, rms] : points) {
        if (bytes > 0 && rms > 0 && !std::isinf(rms))
            out << f.x(double(bytes)) << ',' << f.y(rms) << ' ';
    }
    out << "'/>\n";
    for (const auto& [bytes, rms] : points) {
        if (bytes > 0 && rms > 0 && !std::isinf(rms)) {
            out << "<circle cx='" << f.x(double(bytes)) << "' cy='" << f.y(rms)
                << "' r='2.5' fill='" << colour << "'/>\n";
        }
    }
    const double ly = f.top + 16 + 20 * index, lx = f.width - f.right + 12;
    out << "<line x1='" << lx << "' y1='" << ly << "' x2='" << lx + 24 << "' y2='" << ly
        << "' stroke='" << colour << "' stroke-width='2'" << dash << "/><text x='" << lx + 30
        << "' y='" << ly + 4 << "' font-size='12'>" << label << "</text>\n";
}

std::string xml_escaped(const std::string& text) {
    std::string out;
    for (const char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

}  // namespace

void write_rd_text(std::ostream& out, const std::vector<RdRow>& rows, const RdOptions& options) {
    std::vector<TableColumn> columns = {{"", "mesh", Align::left},
                                        {"", "V", Align::right},
                                        {"", "LODs", Align::right},
                                        {"", "draco B", Align::right}};
    for (const double share : k_rd_budgets)
        columns.push_back(
            {"pmc RMS / best rung's RMS at a share of draco B", budget_header(share)});
    TextTable table(columns);
    for (const RdRow& row : rows) {
        if (row.error) {
            table.add_note_row({row.label}, "error: " + *row.error);
            continue;
        }
        std::vector<std::string> cells = {row.label, std::to_string(row.vertices),
                                          std::to_string(row.lods.size()),
                                          std::to_string(row.one_file_bytes())};
        for (const RdBudget& budget : row.budgets)
            cells.push_back(ratio_cell(budget));
        table.add_row(std::move(cells));
    }
    const std::vector<BudgetSummary> summary = summarize_budgets(rows);
    std::vector<std::string> medians = {"median", "", "", ""}, counts = {"ratio <= 1", "", "", ""};
    for (const BudgetSummary& s : summary) {
        medians.push_back(s.ratios.empty() ? "n/a" : format("%.2f", median(s.ratios)));
        counts.push_back(std::to_string(s.at_most_one) + "/" + std::to_string(s.ratios.size()));
    }
    table.add_row(std::move(medians));
    table.add_row(std::move(counts));
    table.print(out);
    out << "\nRMS and maximum distances are relative to the input's bounding-box diagonal, "
        << options.samples << " area samples a surface; pmc LODs triangulated along the surface.\n"
        << "Rungs: OpenMesh Decimater (ModQuadric + ModNormalFlipping) to 1..64% of the vertices "
           "and the full mesh, each its own Draco file (level "
        << k_rd_draco_level << ", " << options.bits
        << " bits). '-': no pmc LOD fits; 'n/a': no rung fits.\n"
        << "Positions and faces only on both sides: a file's attributes are left out";
    std::size_t left_out = 0;
    for (const RdRow& row : rows)
        left_out += row.attributes_left_out > 0 ? 1 : 0;
    if (left_out > 0)
        out << " (" << left_out << " of the meshes have some; pmc bench measures them)";
    out << ".\n";
}

void write_rd_json(std::ostream& out, const std::vector<RdRow>& rows, const RdOptions& options) {
    JsonWriter json(out);
    json.begin_object();
    json.key("meshes");
    json.begin_array();
    for (const RdRow& row : rows)
        write_json_row(json, row);
    json.end_array();
    json.key("summary");
    json.begin_object();
    json.field("bits", options.bits);
    json.field("samples", options.samples);
    json.key("budgets");
    json.begin_array();
    const std::vector<BudgetSummary> summary = summarize_budgets(rows);
    for (std::size_t b = 0; b < summary.size(); ++b) {
        json.begin_object();
        json.field("share", k_rd_budgets[b]);
        json.field("meshes", static_cast<std::uint64_t>(summary[b].ratios.size()));
        json.key("median_ratio");
        summary[b].ratios.empty() ? json.null() : json.value(median(summary[b].ratios));
        json.field("at_most_one", static_cast<std::uint64_t>(summary[b].at_most_one));
        json.end_object();
    }
    json.end_array();
    json.end_object();
    json.end_object();
    out << '\n';
}

void write_rd_svg(std::ostream& out, const RdRow& row) {
    const PlotFrame f = frame_for(row);
    out << "<svg xmlns='http://www.w3.org/2000/svg' width='" << f.width << "' height='" << f.height
        << "' font-family='sans-serif'>\n<rect width='100%' height='100%' "
        << "fill='white'/>\n<text x='" << f.left << "' y='18' font-size='14'>"
        << xml_escaped(row.label) << ": RMS against bytes</text>\n";
    svg_axes(out, f);
    std::vector<std::pair<std::uint64_t, double>> surface, fan, ladder;
    for (const RdLod& lod : row.lods) {
        surface.emplace_back(lod.bytes, lod.surface.rms);
        fan.emplace_back(lod.bytes, lod.fan.rms);
    }
    for (const LadderRung& rung : row.ladder)
        ladder.emplace_back(rung.bytes, rung.distance.rms);
    svg_series(out, f, surface, "#c0392b", "", "pmc LODs", 0);
    svg_series(out, f, fan, "#e59866", " stroke-dasharray='4 3'", "pmc, fans", 1);
    svg_series(out, f, ladder, "#2471a3", "", "QEM + Draco", 2);
    out << "</svg>\n";
}

}  // namespace pmc::cli

// pmc bench: pmc against Draco on a set of mesh files. For every mesh, sizes (bytes, bits per
// vertex split into connectivity, geometry and base), LOD count, encode and decode times
// (medians of --runs runs), Draco at levels 7 and 10, and for polygon meshes what Draco needs to
// restore the polygons (bench_report.hpp explains every field); for meshes with attributes, the
// same with them beside Draco holding them (--attribute-bits, --normal-bits and
// --exact-attributes set both). A mesh that fails to read,
// encode or decode gets a row with its error and the bench goes on; the command fails only when
// no mesh could be read at all.

#include "attribute_options.hpp"
#include "bench_measure.hpp"
#include "bench_rd.hpp"
#include "bench_rd_report.hpp"
#include "bench_report.hpp"
#include "commands.hpp"
#include "pmc/io/file.hpp"

#include "pmc/codec/codec.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace pmc::cli {

namespace {

namespace fs = std::filesystem;

struct BenchArgs {
    std::vector<std::string> inputs;
    BenchOptions options;
    bool json = false;
    bool rd = false;
    RdOptions rd_options;
    std::string plots;  // --rd: a directory for one SVG per mesh; empty for none
};

struct BenchInput {
    fs::path path;
    std::string label;
};

bool is_mesh_file_name(const fs::path& path) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension == ".off" || extension == ".obj" || extension == ".ply";
}

// The mesh files under `root`, sorted by path, labelled relative to it. A directory that cannot
// be walked is a usage error: the bench would silently measure less than asked.
std::vector<BenchInput> scan_directory(const fs::path& root) {
    std::vector<BenchInput> found;
    std::error_code error;
    fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, error);
    for (; !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
        if (it->is_regular_file(error) && is_mesh_file_name(it->path()))
            found.push_back({it->path(), it->path().lexically_relative(root).string()});
    }
    if (error)
        throw CommandError(root.string() + ": cannot scan: " + error.message(), k_exit_failure);
    std::sort(found.begin(), found.end(),
              [](const BenchInput& a, const BenchInput& b) { return a.path < b.path; });
    return found;
}

// Directories are scanned; anything else is measured as given (a missing or unreadable file
// becomes an error row).
std::vector<BenchInput> collect_inputs(const std::vector<std::string>& arguments) {
    std::vector<BenchInput> inputs;
    for (const std::string& argument : arguments) {
        std::error_code error;
        if (fs::is_directory(argument, error)) {
            std::vector<BenchInput> found = scan_directory(argument);
            inputs.insert(inputs.end(), found.begin(), found.end());
        } else {
            inputs.push_back({argument, argument});
        }
    }
    return inputs;
}

// Progress on stderr, only for a person watching: a bench of a large corpus takes minutes.
void report_progress(std::size_t index, std::size_t count, const std::string& label, bool failed,
                     double seconds) {
    static const bool interactive = isatty(STDERR_FILENO) != 0;
    if (!interactive)
        return;
    std::fprintf(stderr, "[%zu/%zu] %s: %s (%.1f s)\n", index + 1, count, label.c_str(),
                 failed ? "error" : "ok", seconds);
}

// "sub/mesh.obj" -> "sub_mesh.obj.svg"; "../corpus/mesh.obj" -> "corpus_mesh.obj.svg".
fs::path plot_name(const std::string& label) {
    std::string name;
    for (const fs::path& part : fs::path(label).lexically_normal()) {
        if (part == ".." || part == "." || part == "/" || part.empty())
            continue;
        name += (name.empty() ? "" : "_") + part.string();
    }
    return name + ".svg";
}

void write_plots(const std::vector<RdRow>& rows, const fs::path& directory) {
    std::error_code error;
    fs::create_directories(directory, error);
    if (error)
        throw CommandError(directory.string() + ": cannot create: " + error.message(),
                           k_exit_failure);
    for (const RdRow& row : rows) {
        if (row.error)
            continue;
        std::ostringstream svg;
        write_rd_svg(svg, row);
        if (const Status written =
                io::write_file_atomically(directory / plot_name(row.label), svg.str());
            !written.ok())
            throw CommandError(written.error());
    }
}

void run_rd_bench(const BenchArgs& args, const std::vector<BenchInput>& inputs) {
    RdOptions options = args.rd_options;
    options.bits = args.options.bits;
    std::vector<RdRow> rows;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
        const auto start = std::chrono::steady_clock::now();
        rows.push_back(measure_rd(inputs[i].path, inputs[i].label, options));
        const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
        report_progress(i, inputs.size(), rows.back().label, rows.back().error.has_value(),
                        elapsed.count());
    }
    if (args.json)
        write_rd_json(std::cout, rows, options);
    else
        write_rd_text(std::cout, rows, options);
    std::cout.flush();
    if (!args.plots.empty())
        write_plots(rows, args.plots);
    const bool any_measured =
        std::any_of(rows.begin(), rows.end(), [](const RdRow& r) { return !r.error; });
    if (!any_measured)
        throw CommandError("none of the " + std::to_string(rows.size()) + " files was measured",
                           k_exit_failure);
}

void run_bench(const BenchArgs& args) {
    const std::vector<BenchInput> inputs = collect_inputs(args.inputs);
    if (inputs.empty())
        throw CommandError("no .off, .obj or .ply file found", k_exit_failure);
    if (args.rd) {
        run_rd_bench(args, inputs);
        return;
    }
    std::vector<BenchRow> rows;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
        const auto start = std::chrono::steady_clock::now();
        rows.push_back(measure_mesh(inputs[i].path, inputs[i].label, args.options));
        const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
        report_progress(i, inputs.size(), rows.back().label, rows.back().error.has_value(),
                        elapsed.count());
    }
    const BenchSummary summary = summarize(rows);
    if (args.json)
        write_bench_json(std::cout, rows, summary, args.options);
    else
        write_bench_text(std::cout, rows, summary, args.options);
    std::cout.flush();
    const bool any_read =
        std::any_of(rows.begin(), rows.end(), [](const BenchRow& r) { return r.read; });
    if (!any_read)
        throw CommandError("none of the " + std::to_string(rows.size()) + " files could be read",
                           k_exit_failure);
}

}  // namespace

void register_bench_command(CLI::App& app) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* command = app.add_subcommand(
        "bench", "Compare pmc with Draco (levels 7 and 10) on mesh files and directories");
    command
        ->add_option("inputs", args->inputs,
                     "Mesh files, or directories scanned recursively for .off/.obj/.ply")
        ->required();
    command->add_option("--bits", args->options.bits, "Quantization bits per axis (pmc and Draco)")
        ->check(CLI::Range(codec::k_min_bits, codec::k_max_bits))
        ->capture_default_str();
    command->add_option("--runs", args->options.runs, "Runs per timing (the median is reported)")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    command->add_flag("--json", args->json, "Write {\"meshes\": [...], \"summary\": {...}}");
    command->add_flag("--exact-positions", args->options.exact_positions,
                      "Encode with pmc encode --exact-positions (its cost: the JSON's "
                      "pmc.restore.exact_bytes)");
    add_attribute_options(*command, args->options.attributes);
    command->add_flag("--rd", args->rd,
                      "Rate against distortion: every LOD's RMS and maximum distance beside a "
                      "ladder of quadric-simplified Draco files");
    command
        ->add_option("--samples", args->rd_options.samples,
                     "--rd: area samples on each surface per distance")
        ->check(CLI::Range(1000u, 10000000u))
        ->capture_default_str();
    command->add_option("--plots", args->plots, "--rd: write one SVG plot per mesh into DIR");
    command->add_flag("--plain-decimation", args->rd_options.plain_decimation,
                      "--rd: encode without the decimation's error gate (pmc encode "
                      "--plain-decimation), to measure what it buys");
    command->footer(
        "Bits per vertex: conn and geom are the entropy-coded connectivity symbols and geometry\n"
        "residuals; base is the stream header, LOD table and base mesh; total = 8 * bytes / V.\n"
        "For polygon meshes Draco's size includes the Shannon entropy of the fan triangulation's\n"
        "added-edge flags (paper, Table 1); pmc/draco compares with that at level 10.");
    command->callback([args] { run_bench(*args); });
}

}  // namespace pmc::cli

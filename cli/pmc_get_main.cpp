// pmc-get: one LOD of an archived model, reading only that LOD's prefix of its stream.
//   pmc-get MODEL [--max-bytes SIZE | --lod K | --max-vertices N] [--max-error E [--hausdorff]]
//           [--triangulate] [--no-attributes] [-o OUT | -o -] [--db PATH|URI]
// Finds MODEL (exact name or unique suffix), picks the finest LOD within the budget (the full
// mesh without one; with --max-error the coarsest LOD whose stored error is at most E, or with
// --max-bytes too the finest within the bytes, which must meet E), reads exactly
// lods[K].byte_end bytes of the stream (see
// pmc/storage/fetch.hpp), decodes them and writes the mesh; stdout (OFF text) by default or
// with -o -. Reports the LOD, its counts and the bytes read on stderr. Exit status: 0 done,
// 1 failed (unknown model, nothing fits, I/O), 2 bad command line.

#include <chrono>
#include <cstdint>
#include <exception>
#include <iomanip>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "file_warnings.hpp"
#include "lod_choice.hpp"
#include "pmc/codec/triangulate.hpp"
#include "pmc/io/byte_size.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/io/printable.hpp"
#include "pmc/storage/fetch.hpp"
#include "pmc/storage/paths.hpp"

namespace {

using pmc::cli::CommandError;

struct GetArgs {
    std::string model;
    std::string max_bytes;
    std::uint32_t lod = 0;
    std::uint64_t max_vertices = 0;
    double max_error = 0;
    bool hausdorff = false;
    bool triangulate = false;
    bool no_attributes = false;
    std::string output = "-";
    std::string db;
    std::string store;
    CLI::Option* max_bytes_option = nullptr;
    CLI::Option* lod_option = nullptr;
    CLI::Option* max_vertices_option = nullptr;
    CLI::Option* max_error_option = nullptr;
};

template <typename T>
T value_or_fail(pmc::Result<T> result) {
    if (!result.ok()) {
        throw CommandError(result.error());
    }
    return std::move(result).value();
}

pmc::cli::LodCriterion criterion_of(const GetArgs& args) {
    std::optional<std::uint64_t> max_bytes;
    if (args.max_bytes_option->count() > 0) {
        auto bytes = pmc::io::parse_byte_size(args.max_bytes);
        if (!bytes.ok()) {
            throw CommandError(bytes.error(), pmc::cli::k_exit_usage);
        }
        max_bytes = *bytes;
    }
    if (args.max_error_option->count() > 0) {
        return pmc::cli::ErrorBudget{
            args.max_error,
            args.hausdorff ? pmc::cli::ErrorMeasure::hausdorff : pmc::cli::ErrorMeasure::rms,
            max_bytes};
    }
    if (max_bytes) {
        return pmc::cli::ByteBudget{*max_bytes};
    }
    if (args.lod_option->count() > 0) {
        return pmc::cli::LodIndex{args.lod};
    }
    if (args.max_vertices_option->count() > 0) {
        return pmc::cli::VertexBudget{args.max_vertices};
    }
    return pmc::cli::FinestLod{};
}

void write_mesh(const pmc::Mesh& mesh, const std::string& output) {
    const auto format = output == "-" ? pmc::Result<pmc::io::MeshFormat>(pmc::io::MeshFormat::off)
                                      : pmc::io::format_from_path(output);
    if (format.ok()) {
        pmc::cli::warn_loss(std::cerr, output, pmc::cli::Loss::not_written,
                            pmc::io::not_written(mesh, *format));
    }
    if (output == "-") {
        const std::string text = pmc::io::format_mesh(mesh, pmc::io::MeshFormat::off);
        std::cout.write(text.data(), static_cast<std::streamsize>(text.size()));
        std::cout.flush();
        if (!std::cout) {
            throw CommandError("cannot write to standard output", pmc::cli::k_exit_failure);
        }
        return;
    }
    const pmc::Status written = pmc::io::write_mesh_file(mesh, output);
    if (!written.ok()) {
        throw CommandError(written.error());
    }
}

void run_get(const GetArgs& args) {
    const auto start = std::chrono::steady_clock::now();
    const pmc::cli::LodCriterion criterion = criterion_of(args);
    if (args.output != "-") {
        // Refuse an unknown extension before any reading.
        value_or_fail(pmc::io::format_from_path(args.output));
    }
    pmc::storage::Archive archive = value_or_fail(
        pmc::storage::open_archive({args.db, args.store}, pmc::storage::ArchiveAccess::read));
    const pmc::storage::LodChooser choose = [&](const pmc::storage::CatalogEntry& entry) {
        return pmc::cli::choose_lod(pmc::storage::stream_info_of(entry), criterion);
    };
    const pmc::storage::FetchedPrefix fetched = value_or_fail(
        pmc::storage::fetch_prefix(archive.catalog, archive.store, args.model, choose));
    const pmc::codec::Decoded decoded = value_or_fail(pmc::storage::decode_prefix(
        fetched, args.no_attributes ? pmc::storage::FetchAttributes::no
                                    : pmc::storage::FetchAttributes::yes));
    const pmc::storage::CatalogEntry& entry = fetched.entry;
    if (entry.status == pmc::storage::EntryStatus::failed) {
        std::cerr << "pmc-get: warning: the last archiving of " << pmc::io::printable(entry.name)
                  << " failed (" << pmc::io::printable(entry.error)
                  << "); serving its previous stream\n";
    }
    const pmc::Mesh mesh =
        args.triangulate ? pmc::codec::triangulate(decoded.mesh, pmc::codec::Triangulation::surface)
                         : decoded.mesh;
    write_mesh(mesh, args.output);
    const double milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "pmc-get: " << pmc::io::printable(entry.name) << ": LOD " << fetched.lod << " of "
              << entry.lods.size() << " (0.." << entry.lods.size() - 1
              << "): " << mesh.vertex_count() << " vertices, " << mesh.face_count()
              << (args.triangulate ? " triangles; " : " faces; ") << fetched.bytes_read
              << " bytes read of " << entry.stream->bytes << " in " << std::fixed
              << std::setprecision(2) << milliseconds << " ms";
    if (const auto& distortion = entry.lods[fetched.lod].distortion) {
        std::cerr << std::defaultfloat << std::setprecision(3) << "; distance to the input: RMS "
                  << distortion->rms << ", max " << distortion->hausdorff
                  << " of the bounding-box diagonal";
    }
    std::cerr << '\n';
}

void add_options(CLI::App& app, GetArgs& args) {
    app.add_option("model", args.model, "Catalog name, or a unique suffix of one")->required();
    const CLI::Validator byte_size(
        [](std::string& text) {
            const auto size = pmc::io::parse_byte_size(text);
            return size.ok() ? std::string() : size.error().message;
        },
        "SIZE");
    args.max_bytes_option =
        app.add_option("--max-bytes", args.max_bytes,
                       "Read at most this many bytes (50k = 50,000, 50Ki = 51,200; M, Mi, G, "
                       "Gi): the finest LOD that fits")
            ->check(byte_size);
    args.lod_option = app.add_option("--lod", args.lod, "This LOD index (0 = the base mesh)");
    args.max_vertices_option = app.add_option("--max-vertices", args.max_vertices,
                                              "The finest LOD with at most this many vertices");
    args.max_error_option =
        app.add_option("--max-error", args.max_error,
                       "The coarsest LOD whose stored RMS distance to the input (relative to "
                       "the bounding-box diagonal) is at most this; with --max-bytes, the finest "
                       "LOD within the bytes, which must meet it")
            ->check(CLI::PositiveNumber);
    app.add_flag("--hausdorff", args.hausdorff,
                 "--max-error bounds the maximum distance instead of the RMS");
    app.add_flag("--triangulate", args.triangulate,
                 "Write the LOD's polygons as triangles that follow the surface");
    app.add_flag("--no-attributes", args.no_attributes,
                 "The geometry alone, without the stream's attributes and metadata lines");
    args.max_bytes_option->excludes(args.lod_option)->excludes(args.max_vertices_option);
    args.lod_option->excludes(args.max_vertices_option)->excludes(args.max_error_option);
    args.max_vertices_option->excludes(args.max_error_option);
    app.add_option("-o,--output", args.output,
                   "Mesh file to write (.off, .obj, .ply), or - for OFF on stdout (default)");
    app.add_option("--db", args.db,
                   "Catalog: a SQLite file or a postgresql:// URI "
                   "(default: $PMC_DB, else the per-user data dir)");
    app.add_option("--store", args.store,
                   "Stream store (default: $PMC_STORE, else the one the catalog records)");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"pmc-get: fetch one level of detail of an archived mesh, reading only its bytes",
                 "pmc-get"};
    GetArgs args;
    add_options(app, args);
    try {
        app.parse(argc, argv);
        run_get(args);
    } catch (const CLI::ParseError& error) {
        if (error.get_exit_code() == 0) {
            return app.exit(error);
        }
        std::cerr << "pmc-get: error: " << error.what() << "\n\n" << app.help();
        return pmc::cli::k_exit_usage;
    } catch (const CommandError& error) {
        std::cerr << "pmc-get: error: " << error.what() << '\n';
        return error.exit_code();
    } catch (const std::exception& error) {
        std::cerr << "pmc-get: internal error: " << error.what() << '\n';
        return pmc::cli::k_exit_failure;
    }
    return pmc::cli::k_exit_ok;
}

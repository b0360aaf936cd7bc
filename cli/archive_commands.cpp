// pmc add, list and show: the archive without the daemon. Thin over pmc::storage: naming,
// archiving and every rule about the catalog live there; here are flags and formatting.

#include <charconv>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "archive_location.hpp"
#include "attribute_options.hpp"
#include "catalog_json.hpp"
#include "commands.hpp"
#include "distortion_format.hpp"
#include "file_warnings.hpp"
#include "json_writer.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/io/byte_size.hpp"
#include "pmc/io/file.hpp"
#include "pmc/io/printable.hpp"
#include "pmc/parallel/tbb_concurrency.hpp"
#include "pmc/storage/archiver.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/paths.hpp"
#include "pmc/storage/source_stamp.hpp"
#include "thread_option.hpp"

namespace pmc::cli {

namespace {

using storage::CatalogEntry;

template <typename T>
T value_or_fail(Result<T> result) {
    if (!result.ok()) {
        throw CommandError(result.error());
    }
    return std::move(result).value();
}

std::string fixed(double value, int digits) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(digits) << value;
    return out.str();
}

// --- add -------------------------------------------------------------------------------------

struct AddArgs {
    std::vector<std::string> files;
    std::string files_from;
    std::string shard;
    LocationArgs location;
    std::string root;
    int bits = codec::k_default_bits;
    std::string max_file_bytes;
    bool no_draco_baseline = false;
    bool force = false;
    bool exact_positions = false;
    unsigned threads = 0;
    AttributePrecision attributes;
};

void print_outcome(const storage::ArchiveOutcome& outcome) {
    if (outcome.status != storage::EntryStatus::archived) {
        std::cout << "failed    " << io::printable(outcome.name) << ": "
                  << io::printable(outcome.error ? outcome.error->message : "")
                  << (outcome.kept_previous_stream ? " (previous stream kept)" : "") << '\n';
        return;
    }
    std::cout << "archived  " << io::printable(outcome.name) << ": " << outcome.source_bytes
              << " -> " << outcome.stream_bytes << " bytes";
    if (outcome.stream_bytes > 0) {
        std::cout << " ("
                  << fixed(static_cast<double>(outcome.source_bytes) /
                               static_cast<double>(outcome.stream_bytes),
                           2)
                  << "x)";
    }
    if (outcome.draco_bytes) {
        std::cout << ", Draco " << *outcome.draco_bytes << " bytes";
    }
    std::cout << ", " << fixed(outcome.seconds, 2) << " s\n";
}

// One file of `pmc add`; false when it failed (recorded in the catalog when it has a name).
bool add_one(const AddArgs& args, const std::string& file, std::uint64_t max_file_bytes,
             codec::Concurrency* concurrency, storage::Archiver& archiver) {
    const Result<std::string> name = storage::archive_name(file, args.root);
    if (!name.ok()) {
        // No name, so nothing to record: said here, and counted as a failure.
        std::cout << "failed    " << io::printable(name.error().message) << '\n';
        return false;
    }
    storage::ArchiveRequest request;
    request.source = file;
    request.name = *name;
    request.options.bits = args.bits;
    request.options.exact_positions = args.exact_positions;
    request.options.concurrency = concurrency;
    apply_attribute_precision(args.attributes, request.options);
    request.draco_baseline = !args.no_draco_baseline;
    request.max_file_bytes = max_file_bytes;
    if (!args.force && value_or_fail(archiver.is_unchanged(request.source, request.name))) {
        std::cout << "unchanged " << io::printable(request.name) << '\n';
        return true;
    }
    const storage::PreparedArchive prepared = storage::prepare_archive(request);
    const storage::ArchiveOutcome outcome = value_or_fail(archiver.commit(prepared));
    warn_loss(std::cerr, file, Loss::not_kept, outcome.not_kept);
    print_outcome(outcome);
    return outcome.status == storage::EntryStatus::archived;
}

// --shard K/N: this process archives the files whose name (relative to --root, as the catalog
// will hold it; the path as given when it has none) hashes to K modulo N, so that N processes
// given the same list (a Slurm job array, a Kubernetes indexed Job, one per host) archive each
// file once between them, wherever the list's paths are mounted.
struct Shard {
    std::uint64_t index = 0, count = 1;
};

Shard parse_shard(const std::string& text) {
    const std::size_t slash = text.find('/');
    std::uint64_t index = 0, count = 0;
    const auto parse = [](std::string_view part, std::uint64_t& out) {
        const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), out);
        return error == std::errc{} && end == part.data() + part.size() && !part.empty();
    };
    if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), index) ||
        !parse(std::string_view(text).substr(slash + 1), count) || count == 0 || index >= count) {
        throw CommandError("--shard " + io::printable(text) +
                               ": expected K/N with 0 <= K < N (e.g. 0/4 for the first of four)",
                           k_exit_usage);
    }
    return {index, count};
}

bool in_shard(const AddArgs& args, const Shard& shard, const std::string& file) {
    if (shard.count == 1)
        return true;
    const Result<std::string> name = storage::archive_name(file, args.root);
    // XXH3-64, the catalog's content hash: the same on every host and build.
    return storage::content_hash(name.ok() ? *name : file) % shard.count == shard.index;
}

// The positional files, then --files-from's lines (a file, or - for standard input; empty
// lines skipped).
std::vector<std::string> files_to_add(const AddArgs& args) {
    std::vector<std::string> files = args.files;
    if (args.files_from.empty())
        return files;
    std::string text;
    if (args.files_from == "-") {
        text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    } else {
        text = value_or_fail(io::read_file(args.files_from)).view();
    }
    std::istringstream list(text);
    for (std::string line; std::getline(list, line);) {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (!line.empty())
            files.push_back(line);
    }
    return files;
}

void run_add(const AddArgs& args) {
    const std::uint64_t max_file_bytes =
        args.max_file_bytes.empty() ? io::k_default_max_file_bytes
                                    : value_or_fail(io::parse_byte_size(args.max_file_bytes));
    const Shard shard = args.shard.empty() ? Shard{} : parse_shard(args.shard);
    const std::vector<std::string> listed = files_to_add(args);
    if (listed.empty())
        throw CommandError("no files to add (give files, or --files-from)", k_exit_usage);
    std::vector<std::string> files;
    for (const std::string& file : listed) {
        if (in_shard(args, shard, file))
            files.push_back(file);
    }
    if (shard.count > 1) {
        std::cerr << "shard " << shard.index << "/" << shard.count << ": " << files.size()
                  << " of the " << listed.size() << " files\n";
    }
    storage::Archive archive = open_archive(args.location, storage::ArchiveAccess::write);
    storage::Archiver archiver(archive.catalog, archive.store);
    const parallel::EncodeThreads threads(args.threads);
    std::size_t failed = 0;
    for (const std::string& file : files) {
        failed += add_one(args, file, max_file_bytes, threads.concurrency(), archiver) ? 0 : 1;
    }
    if (failed > 0) {
        throw CommandError(std::to_string(failed) + " of " + std::to_string(files.size()) +
                               " files failed (see above; those with a name are recorded in the "
                               "catalog: see pmc list)",
                           k_exit_failure);
    }
}

void add_add(CLI::App& app) {
    auto args = std::make_shared<AddArgs>();
    CLI::App* command = app.add_subcommand(
        "add", "Archive mesh files into the catalog (the batch path, without the daemon)");
    command->add_option("files", args->files, "Mesh files (.off, .obj, .ply)");
    command->add_option("--files-from", args->files_from,
                        "Also the files listed in this file, one path a line (- for standard "
                        "input)");
    command->add_option("--shard", args->shard,
                        "K/N: archive only the files whose name hashes to K of N (0 <= K < N), "
                        "so N processes given the same files archive each once");
    add_location_options(command, args->location);
    command->add_option("--root", args->root,
                        "Names are paths relative to this directory, without extension; a file "
                        "outside it fails (default: the file's stem)");
    command->add_option("--max-file-bytes", args->max_file_bytes,
                        "Refuse, unread, files larger than this (default 2Gi; 50k = 50,000, "
                        "50Ki = 51,200; M, Mi, G, Gi)");
    command->add_option("--bits", args->bits, "Quantization bits per axis")
        ->check(CLI::Range(codec::k_min_bits, codec::k_max_bits));
    command->add_flag("--no-draco-baseline", args->no_draco_baseline,
                      "Do not measure Draco's size for comparison");
    command->add_flag("--force", args->force, "Archive again even when the source is unchanged");
    command->add_flag("--exact-positions", args->exact_positions,
                      "Keep every coordinate bit for bit (default: quantized to --bits)");
    add_thread_option(*command, args->threads);
    add_attribute_options(*command, args->attributes);
    command->callback([args] { run_add(*args); });
}

// --- list ------------------------------------------------------------------------------------

struct ListArgs {
    LocationArgs location;
    bool json = false;
};

// Entries whose source holds what the stream does not keep, listed under the table.
void print_not_kept_notes(const std::vector<CatalogEntry>& entries) {
    bool any = false;
    for (const CatalogEntry& entry : entries) {
        if (entry.not_kept.empty())
            continue;
        if (!any) {
            std::cout << "\nnot kept from the source (+; the source is not safe to delete):\n";
            any = true;
        }
        std::cout << "  " << io::printable(entry.name) << ": "
                  << io::printable(io::not_kept_text(entry.not_kept)) << '\n';
    }
}

std::string status_cell(const CatalogEntry& entry) {
    const bool kept = entry.status == storage::EntryStatus::failed && entry.has_stream();
    return std::string(storage::status_name(entry.status)) + (kept ? "*" : "") +
           (entry.not_kept.empty() ? "" : "+");
}

void print_list_text(const std::vector<CatalogEntry>& entries) {
    std::cout << std::left << std::setw(32) << "NAME" << std::setw(10) << "STATUS" << std::right
              << std::setw(10) << "VERTICES" << std::setw(10) << "FACES" << std::setw(12)
              << "SOURCE" << std::setw(10) << "STREAM" << std::setw(8) << "RATIO" << std::setw(10)
              << "DRACO" << std::setw(9) << "VS-DRACO" << '\n';
    bool any_failed = false;
    for (const CatalogEntry& entry : entries) {
        any_failed |= entry.status == storage::EntryStatus::failed;
        const auto ratio = ratio_of(entry);
        const auto vs = versus_draco(entry);
        std::cout << std::left << std::setw(32) << io::printable(entry.name) << std::setw(10)
                  << status_cell(entry) << std::right << std::setw(10) << entry.vertices
                  << std::setw(10) << entry.faces << std::setw(12)
                  << (entry.stream ? entry.stream->source_bytes : entry.stamp.size) << std::setw(10)
                  << (entry.stream ? std::to_string(entry.stream->bytes) : "-") << std::setw(8)
                  << (ratio ? fixed(*ratio, 2) : "-") << std::setw(10)
                  << (entry.draco_bytes ? std::to_string(*entry.draco_bytes) : "-") << std::setw(9)
                  << (vs ? fixed(*vs, 3) : "-") << '\n';
    }
    if (any_failed) {
        std::cout << "\nfailures (* = the previous good stream is kept and still served):\n";
        for (const CatalogEntry& entry : entries) {
            if (entry.status == storage::EntryStatus::failed) {
                std::cout << "  " << io::printable(entry.name) << ": " << io::printable(entry.error)
                          << '\n';
            }
        }
    }
    print_not_kept_notes(entries);
}

void run_list(const ListArgs& args) {
    storage::Archive archive = open_archive(args.location, storage::ArchiveAccess::read);
    const std::vector<CatalogEntry> entries = value_or_fail(archive.catalog.list());
    if (!args.json) {
        print_list_text(entries);
        return;
    }
    JsonWriter json(std::cout);
    write_entry_array(json, entries);
    std::cout << '\n';
}

void add_list(CLI::App& app) {
    auto args = std::make_shared<ListArgs>();
    CLI::App* command =
        app.add_subcommand("list", "List the catalog: sizes, ratio to the source, Draco's size");
    add_location_options(command, args->location);
    command->add_flag("--json", args->json, "Print a JSON list of objects instead of a table");
    command->callback([args] { run_list(*args); });
}

// --- show ------------------------------------------------------------------------------------

struct ShowArgs {
    std::string model;
    LocationArgs location;
    bool json = false;
};

void print_show_text(const CatalogEntry& entry) {
    const auto ratio = ratio_of(entry);
    const auto vs = versus_draco(entry);
    std::cout << "name:             " << io::printable(entry.name) << '\n'
              << "status:           " << storage::status_name(entry.status) << '\n';
    if (!entry.error.empty()) {
        std::cout << "error:            " << io::printable(entry.error) << '\n';
    }
    std::cout << "source:           " << io::printable(entry.source_path) << " ("
              << entry.input_format << ", " << entry.stamp.size << " bytes, XXH3 "
              << storage::hash_to_hex(entry.stamp.content_hash) << ")\n"
              << "mesh:             " << entry.vertices << " vertices, " << entry.faces
              << " faces, degrees " << entry.degree_histogram << '\n'
              << "options:          " << entry.encoder_options << '\n';
    for (std::size_t i = 0; i < entry.not_kept.size(); ++i) {
        std::cout << (i == 0 ? "not kept:         " : "                  ")
                  << io::printable(entry.not_kept[i]) << '\n';
    }
    std::cout << "stream:           "
              << (entry.stream
                      ? entry.stream->location + " (" + std::to_string(entry.stream->bytes) +
                            " bytes" + (ratio ? ", " + fixed(*ratio, 2) + "x" : "") + ")"
                      : std::string("none"))
              << '\n'
              << "draco:            "
              << (entry.draco_bytes ? std::to_string(*entry.draco_bytes) + " bytes" +
                                          (vs ? " (pmc/draco " + fixed(*vs, 3) + ")" : "")
                                    : std::string("not measured"))
              << '\n'
              << "times:            encode " << fixed(entry.encode_seconds, 3) << " s, total "
              << fixed(entry.total_seconds, 3) << " s\n";
    if (entry.lods.empty()) {
        return;
    }
    std::cout << "\n  LOD       BYTES   VERTICES      FACES       RMS       MAX\n";
    for (const storage::LodRow& lod : entry.lods) {
        std::cout << std::setw(5) << lod.index << std::setw(12) << lod.byte_end << std::setw(11)
                  << lod.vertices << std::setw(11) << lod.faces
                  << distortion_cells(lod.distortion, 10) << '\n';
    }
    std::cout << "  (RMS and MAX: the LOD's distance to the input, relative to its bounding-box "
                 "diagonal)\n";
}

void run_show(const ShowArgs& args) {
    storage::Archive archive = open_archive(args.location, storage::ArchiveAccess::read);
    const CatalogEntry entry = value_or_fail(archive.catalog.find(args.model));
    if (args.json) {
        JsonWriter json(std::cout);
        json.begin_object();
        write_show_fields(json, entry);
        json.end_object();
        std::cout << '\n';
    } else {
        print_show_text(entry);
    }
}

void add_show(CLI::App& app) {
    auto args = std::make_shared<ShowArgs>();
    CLI::App* command = app.add_subcommand("show", "Show one catalog entry and its LOD table");
    command->add_option("model", args->model, "Catalog name, or a unique suffix of one")
        ->required();
    add_location_options(command, args->location);
    command->add_flag("--json", args->json, "Print a JSON object (lods shaped like pmc info's)");
    command->callback([args] { run_show(*args); });
}

}  // namespace

void register_archive_commands(CLI::App& app) {
    add_add(app);
    add_list(app);
    add_show(app);
}

}  // namespace pmc::cli

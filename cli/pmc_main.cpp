// pmc: the command-line front end. Parses, runs one subcommand, maps failures to exit codes:
// 0 success, 1 the command failed, 2 the command line is wrong.

#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "pmc/io/printable.hpp"

namespace {

// "pmc" or "pmc <subcommand>", for messages.
std::string command_name(CLI::App& app) {
    const auto selected = app.get_subcommands();
    return selected.empty() ? "pmc" : "pmc " + selected.front()->get_name();
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"pmc: progressive, lossless archival of polygon meshes", "pmc"};
    app.require_subcommand(1);

    pmc::cli::register_codec_commands(app);
    pmc::cli::register_archive_commands(app);
    // Further command groups register here, one line each (archive commands, bench).
    pmc::cli::register_bench_command(app);
    pmc::cli::register_serve_command(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
        // --help and the like are "errors" with exit code 0; app.exit prints what they ask for.
        if (error.get_exit_code() == 0) {
            return app.exit(error);
        }
        // app.help() shows the selected subcommand's usage when there is one.
        std::cerr << command_name(app) << ": error: " << error.what() << "\n\n" << app.help();
        return pmc::cli::k_exit_usage;
    } catch (const pmc::cli::CommandError& error) {
        std::cerr << command_name(app) << ": error: " << pmc::io::printable(error.what()) << '\n';
        return error.exit_code();
    } catch (const std::exception& error) {
        std::cerr << command_name(app) << ": internal error: " << pmc::io::printable(error.what())
                  << '\n';
        return pmc::cli::k_exit_failure;
    }
    return pmc::cli::k_exit_ok;
}

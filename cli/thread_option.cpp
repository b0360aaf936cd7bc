#include "thread_option.hpp"

#include <CLI/CLI.hpp>

namespace pmc::cli {

void add_thread_option(CLI::App& command, unsigned& threads) {
    command
        .add_option("--threads", threads,
                    "Threads the encode may use: the distortion measurement runs beside the "
                    "decimation (0: every core; 1: the encoding thread alone)")
        ->check(CLI::Range(0u, 1024u))
        ->capture_default_str();
}

}  // namespace pmc::cli

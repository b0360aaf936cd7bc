#pragma once
// The --threads flag that pmc encode and pmc add share: how many threads an encode may use
// (parallel::EncodeThreads: the distortion measurement runs beside the decimation, which stays
// serial). 0, the default: every core the process may run on.

namespace CLI {
class App;
}

namespace pmc::cli {

// Adds --threads to `command`, writing into `threads` (which must outlive parsing).
void add_thread_option(CLI::App& command, unsigned& threads);

}  // namespace pmc::cli

#pragma once
// The subcommands of `pmc`. Each register_* function adds its subcommands to the app; their
// callbacks run during CLI::App::parse(). A command that fails prints nothing itself and throws
// CommandError, which main() reports on stderr ("pmc <command>: error: <message>") and turns into
// the exit code. Usage mistakes CLI11 detects (unknown options, bad values) exit with
// k_exit_usage; so does a CommandError built with it.

#include <stdexcept>
#include <string>

#include "pmc/codec/status.hpp"

namespace CLI {
class App;
}

namespace pmc::cli {

inline constexpr int k_exit_ok = 0;
inline constexpr int k_exit_failure = 1;  // the command ran and failed (bad input, I/O)
inline constexpr int k_exit_usage = 2;    // the command line itself is wrong

class CommandError : public std::runtime_error {
  public:
    explicit CommandError(const Error& error, int exit_code = k_exit_failure)
        : std::runtime_error(error.message), m_exit_code(exit_code) {}
    CommandError(const std::string& message, int exit_code)
        : std::runtime_error(message), m_exit_code(exit_code) {}

    int exit_code() const { return m_exit_code; }

  private:
    int m_exit_code;
};

// encode, decode, info, sample (cli/codec_commands.cpp).
void register_codec_commands(CLI::App& app);
// add, list, show (the archive; cli/archive_commands.cpp).
void register_archive_commands(CLI::App& app);
// bench (cli/bench_command.cpp).
void register_bench_command(CLI::App& app);
// serve (the HTTP server and the viewer; cli/serve_command.cpp).
void register_serve_command(CLI::App& app);

}  // namespace pmc::cli

#pragma once
// Runs a program as a child process with a deadline, capturing its output, its exit status and
// the peak memory it used (wait4's ru_maxrss), optionally as another user. For tests that must
// prove a command neither hangs (a FIFO), nor takes memory it should not (a sparse file whose
// header lies), nor needs more rights than reading (a catalog another user owns).

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace pmc::test {

struct ChildOptions {
    std::chrono::milliseconds timeout{60'000};  // then SIGKILL, and timed_out is set
    std::optional<uid_t> user;                  // run as this user (and its group); needs root
    std::optional<gid_t> group;                 // with `user`: its group (default nogroup)
    std::optional<mode_t> umask;
};

struct ChildRun {
    int exit_code = -1;  // 128 + signal for a death by signal
    bool timed_out = false;
    std::string out, err;
    long max_rss_kib = 0;  // the child's peak resident memory
    double seconds = 0;
};

// Runs argv[0] (a path) with argv. Throws std::runtime_error when it cannot be started.
ChildRun run_child(const std::vector<std::string>& argv, const ChildOptions& options = {});

// The user tests run a reader as: "nobody" (65534), which owns nothing.
inline constexpr uid_t k_nobody = 65534;
inline constexpr gid_t k_nogroup = 65534;

// Whether this process may run a child as another user (it is root).
bool can_switch_user();

// PMC_BINARY_DIR/<relative>, e.g. "cli/pmc".
std::string binary(const std::string& relative);

}  // namespace pmc::test

#pragma once
// Helpers for the tests that run the real pmcd binary: start it with a log file and an
// $NOTIFY_SOCKET the test listens on, wait for it with deadlines, signal it; snapshot a source
// tree to prove pmcd changed nothing; read the catalog back and check it is consistent. Every
// wait has a deadline, so a hung daemon fails the test instead of hanging it.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pmc/codec/mesh.hpp"
#include "pmc/storage/catalog.hpp"
#include "temp_dir.hpp"

namespace pmc::test {

// Sanitized builds encode several times slower: deadlines are generous, and only ever reached
// when something is wrong.
inline constexpr std::chrono::seconds k_batch_timeout{120};

// Polls `condition` every 20 ms until it holds or `timeout` passes; returns the last result.
bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout);

// An AF_UNIX datagram socket in the abstract namespace, playing systemd's part.
class NotifyListener {
  public:
    NotifyListener();
    ~NotifyListener();
    NotifyListener(const NotifyListener&) = delete;
    NotifyListener& operator=(const NotifyListener&) = delete;

    // "@pmc-test-..." as $NOTIFY_SOCKET spells it.
    const std::string& address() const { return m_address; }
    // Waits for a datagram containing the line `state` (e.g. "READY=1"); true when one came.
    bool wait_for(const std::string& state, std::chrono::milliseconds timeout);
    const std::vector<std::string>& received() const { return m_received; }

  private:
    void drain(std::chrono::milliseconds timeout);

    int m_fd = -1;
    std::string m_address;
    std::vector<std::string> m_received;
    std::size_t m_checked = 0;
};

// A running pmcd. The destructor kills (SIGKILL) and reaps it if it still runs.
class PmcdProcess {
  public:
    // Starts PMC_BINARY_DIR/daemon/pmcd with `args`, stdout and stderr to `log`, and
    // NOTIFY_SOCKET set to `notify_socket` when non-empty.
    PmcdProcess(const std::vector<std::string>& args, const std::filesystem::path& log,
                const std::string& notify_socket = {});
    ~PmcdProcess();
    PmcdProcess(const PmcdProcess&) = delete;
    PmcdProcess& operator=(const PmcdProcess&) = delete;

    void signal(int signo) const;
    // The exit status once it exits within `timeout`; nullopt if it is still running. A death
    // by signal gives 128 + the signal number.
    std::optional<int> wait_exit(std::chrono::milliseconds timeout);
    bool running();
    std::string log_text() const;

  private:
    pid_t m_pid = -1;
    std::optional<int> m_status;
    std::filesystem::path m_log;
};

// Runs pmcd to completion (for --once); nullopt if it did not exit within `timeout`.
std::optional<int> run_pmcd(const std::vector<std::string>& args, const std::filesystem::path& log,
                            std::chrono::milliseconds timeout);

// Every file below `root`: relative path -> size, mtime and a hash of the bytes.
using TreeSnapshot = std::map<std::string, std::string>;
TreeSnapshot snapshot_tree(const std::filesystem::path& root);

void write_mesh(const Mesh& mesh, const std::filesystem::path& path);

// name -> catalog entry; empty when the catalog does not exist yet.
std::map<std::string, storage::CatalogEntry> catalog_entries(const storage::CatalogLocation& db);

// Checks (with gtest assertions) that every entry with a stream points at a store file that
// exists and decodes completely, and that the store holds no unreferenced and no temporary
// file.
void expect_consistent_archive(const storage::CatalogLocation& db,
                               const std::filesystem::path& store);

// The fixture of the pmcd suites: a watched directory, the catalog and store beside it (not
// inside), pmcd's log, and lookups in the catalog.
class PmcdTestBase : public TempDirTest {
  protected:
    std::filesystem::path root() const { return temp_path() / "watched"; }
    std::filesystem::path db() const { return temp_path() / "state" / "catalog.sqlite"; }
    std::filesystem::path store() const { return temp_path() / "state" / "streams"; }
    std::filesystem::path log() const { return temp_path() / "pmcd.log"; }

    // --watch root --db --store --threads 2 --no-draco-baseline, then `extra`.
    std::vector<std::string> args(std::vector<std::string> extra) const;
    std::string log_text() const;

    static bool archived(const std::map<std::string, storage::CatalogEntry>& entries,
                         const std::string& name);
    bool all_archived(const std::vector<std::string>& names) const;
};

}  // namespace pmc::test

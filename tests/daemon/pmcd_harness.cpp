#include "pmcd_harness.hpp"

#include "pmc/codec/codec.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/storage/stream_store.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace pmc::test {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
        if (condition()) {
            return true;
        }
        if (std::chrono::steady_clock::now() >= deadline) {
            return false;
        }
        std::this_thread::sleep_for(20ms);
    }
}

NotifyListener::NotifyListener() {
    static std::atomic<int> counter{0};
    m_address = "@pmc-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    m_fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (m_fd < 0) {
        throw std::runtime_error("socket: " + std::string(std::strerror(errno)));
    }
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::memcpy(address.sun_path + 1, m_address.data() + 1, m_address.size() - 1);
    const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + m_address.size());
    if (::bind(m_fd, reinterpret_cast<const sockaddr*>(&address), length) != 0) {
        throw std::runtime_error("bind: " + std::string(std::strerror(errno)));
    }
}

NotifyListener::~NotifyListener() {
    ::close(m_fd);
}

void NotifyListener::drain(std::chrono::milliseconds timeout) {
    pollfd fd{m_fd, POLLIN, 0};
    if (::poll(&fd, 1, static_cast<int>(timeout.count())) <= 0) {
        return;
    }
    char buffer[4096];
    for (;;) {
        const ssize_t length = ::recv(m_fd, buffer, sizeof buffer, MSG_DONTWAIT);
        if (length <= 0) {
            return;
        }
        std::istringstream lines(std::string(buffer, static_cast<std::size_t>(length)));
        for (std::string line; std::getline(lines, line);) {
            m_received.push_back(line);
        }
    }
}

bool NotifyListener::wait_for(const std::string& state, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
        for (; m_checked < m_received.size(); ++m_checked) {
            if (m_received[m_checked] == state) {
                ++m_checked;
                return true;
            }
        }
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left <= 0ms) {
            return false;
        }
        drain(std::min(left, std::chrono::milliseconds(100)));
    }
}

PmcdProcess::PmcdProcess(const std::vector<std::string>& args, const fs::path& log,
                         const std::string& notify_socket)
    : m_log(log) {
    const std::string binary = PMC_BINARY_DIR "/daemon/pmcd";
    std::vector<std::string> env;
    for (char** e = environ; *e != nullptr; ++e) {
        if (std::strncmp(*e, "NOTIFY_SOCKET=", 14) != 0) {
            env.emplace_back(*e);
        }
    }
    if (!notify_socket.empty()) {
        env.push_back("NOTIFY_SOCKET=" + notify_socket);
    }
    std::vector<char*> argv{const_cast<char*>(binary.c_str())};
    for (const std::string& arg : args) {
        argv.push_back(const_cast<char*>(arg.c_str()));
    }
    argv.push_back(nullptr);
    std::vector<char*> envp;
    for (std::string& entry : env) {
        envp.push_back(entry.data());
    }
    envp.push_back(nullptr);

    const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) {
        throw std::runtime_error("cannot open " + log.string());
    }
    m_pid = ::fork();
    if (m_pid == 0) {
        ::dup2(log_fd, STDOUT_FILENO);
        ::dup2(log_fd, STDERR_FILENO);
        ::execve(binary.c_str(), argv.data(), envp.data());
        ::_exit(127);
    }
    ::close(log_fd);
    if (m_pid < 0) {
        throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
    }
}

PmcdProcess::~PmcdProcess() {
    if (running()) {
        ::kill(m_pid, SIGKILL);
        wait_exit(10s);
    }
}

void PmcdProcess::signal(int signo) const {
    ::kill(m_pid, signo);
}

std::optional<int> PmcdProcess::wait_exit(std::chrono::milliseconds timeout) {
    wait_until(
        [this] {
            if (m_status) {
                return true;
            }
            int status = 0;
            if (::waitpid(m_pid, &status, WNOHANG) == m_pid) {
                m_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            }
            return m_status.has_value();
        },
        timeout);
    return m_status;
}

bool PmcdProcess::running() {
    return !wait_exit(0ms).has_value();
}

std::string PmcdProcess::log_text() const {
    std::ifstream in(m_log);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::optional<int> run_pmcd(const std::vector<std::string>& args, const fs::path& log,
                            std::chrono::milliseconds timeout) {
    PmcdProcess process(args, log);
    return process.wait_exit(timeout);
}

TreeSnapshot snapshot_tree(const fs::path& root) {
    TreeSnapshot snapshot;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        struct stat info {};
        ::lstat(entry.path().c_str(), &info);
        std::string identity = std::to_string(info.st_mode) + " " + std::to_string(info.st_size) +
                               " " + std::to_string(info.st_mtim.tv_sec) + "." +
                               std::to_string(info.st_mtim.tv_nsec);
        if (entry.is_regular_file()) {
            std::ifstream in(entry.path(), std::ios::binary);
            std::ostringstream bytes;
            bytes << in.rdbuf();
            identity += " " + std::to_string(std::hash<std::string>{}(bytes.str()));
        }
        snapshot[entry.path().lexically_relative(root).string()] = identity;
    }
    return snapshot;
}

void write_mesh(const Mesh& mesh, const fs::path& path) {
    fs::create_directories(path.parent_path());
    const Status written = io::write_mesh_file(mesh, path);
    ASSERT_TRUE(written.ok()) << written.error().message;
}

std::map<std::string, storage::CatalogEntry> catalog_entries(const storage::CatalogLocation& db) {
    std::map<std::string, storage::CatalogEntry> entries;
    if (!db.is_postgres() && !fs::exists(db.sqlite_path())) {
        return entries;
    }
    storage::CatalogOptions options;
    options.access = storage::CatalogAccess::read;
    auto catalog = storage::Catalog::open(db, options);
    if (!catalog) {
        return entries;
    }
    auto listed = catalog->list();
    if (listed) {
        for (storage::CatalogEntry& entry : *listed) {
            entries[entry.name] = std::move(entry);
        }
    }
    return entries;
}

void expect_consistent_archive(const storage::CatalogLocation& db, const fs::path& store_dir) {
    storage::CatalogOptions options;
    options.access = storage::CatalogAccess::read;
    auto catalog = storage::Catalog::open(db, options);
    ASSERT_TRUE(catalog.ok()) << catalog.error().message;
    auto store = storage::StreamStore::open(store_dir);
    ASSERT_TRUE(store.ok()) << store.error().message;
    auto entries = catalog->list();
    ASSERT_TRUE(entries.ok()) << entries.error().message;

    std::set<std::string> referenced;
    for (const storage::CatalogEntry& entry : *entries) {
        if (!entry.has_stream()) {
            EXPECT_EQ(entry.status, storage::EntryStatus::failed) << entry.name;
            continue;
        }
        referenced.insert(entry.stream->location);
        auto bytes = store->read_prefix(entry.stream->location, entry.stream->bytes);
        ASSERT_TRUE(bytes.ok()) << entry.name << ": " << bytes.error().message;
        auto decoded = codec::decode(*bytes);
        ASSERT_TRUE(decoded.ok()) << entry.name << ": " << decoded.error().message;
        EXPECT_TRUE(decoded->complete) << entry.name;
        EXPECT_EQ(decoded->mesh.face_count(), entry.faces) << entry.name;
    }
    auto locations = store->locations();
    ASSERT_TRUE(locations.ok());
    for (const std::string& location : *locations) {
        EXPECT_TRUE(referenced.count(location) > 0) << "orphaned stream " << location;
    }
    auto temporaries = store->temporaries();
    ASSERT_TRUE(temporaries.ok());
    EXPECT_TRUE(temporaries->empty()) << "temporary files left: " << temporaries->size();
}

std::vector<std::string> PmcdTestBase::args(std::vector<std::string> extra) const {
    std::vector<std::string> all{
        "--watch",        root().string(), "--db", db().string(),        "--store",
        store().string(), "--threads",     "2",    "--no-draco-baseline"};
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
}

std::string PmcdTestBase::log_text() const {
    std::ifstream in(log());
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

bool PmcdTestBase::archived(const std::map<std::string, storage::CatalogEntry>& entries,
                            const std::string& name) {
    const auto it = entries.find(name);
    return it != entries.end() && it->second.status == storage::EntryStatus::archived;
}

bool PmcdTestBase::all_archived(const std::vector<std::string>& names) const {
    const auto entries = catalog_entries(db());
    return std::all_of(names.begin(), names.end(),
                       [&](const std::string& name) { return archived(entries, name); });
}

}  // namespace pmc::test

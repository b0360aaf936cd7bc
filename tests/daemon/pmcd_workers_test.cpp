// Several pmcd workers on one catalog (storage/claims.hpp), SQLite and PostgreSQL: each file is
// archived by exactly one of them, and the files of a worker killed mid-batch are taken over
// once its claims run out.

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "pmc/io/synthetic.hpp"
#include "pmcd_harness.hpp"
#include "test_catalogs.hpp"

namespace pmc::test {
namespace {

namespace fs = std::filesystem;
namespace synthetic = io::synthetic;
using namespace std::chrono_literals;

constexpr int k_workers = 3;
constexpr int k_files = 200;

std::string file_text(const fs::path& path) {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

using storage::test::Backend;

class PmcdWorkersTest : public PmcdTestBase, public ::testing::WithParamInterface<Backend> {
  protected:
    void SetUp() override {
        if (GetParam() == Backend::sqlite) {
            m_catalog = db();
            return;
        }
        const char* server = std::getenv("PMC_TEST_POSTGRES");
        if (server == nullptr || *server == '\0')
            GTEST_SKIP()
                << "PMC_TEST_POSTGRES is not set (deploy/test-postgres.sh starts a server)";
        m_database = std::make_unique<storage::test::ScratchDatabase>(server);
        m_catalog = storage::CatalogLocation(m_database->uri());
    }
    // The catalog all the workers share: pmcd's --db.
    std::string catalog_flag() const {
        return GetParam() == Backend::sqlite ? db().string() : m_database->uri();
    }
    const storage::CatalogLocation& catalog() const { return m_catalog; }

    fs::path worker_log(int worker) const {
        return temp_path() / ("worker" + std::to_string(worker) + ".log");
    }
    std::string worker_log_text(int worker) const { return file_text(worker_log(worker)); }
    // Each worker as if on a host of its own: a dead worker's claims are then freed by their
    // lease running out, as across machines, not by this host seeing the process gone.
    std::unique_ptr<PmcdProcess> start_worker(int worker) {
        ::setenv("PMC_WORKER_HOST", ("host" + std::to_string(worker)).c_str(), 1);
        auto process = std::make_unique<PmcdProcess>(
            std::vector<std::string>{"--watch", root().string(), "--db", catalog_flag(), "--store",
                                     store().string(), "--threads", "1", "--no-draco-baseline",
                                     "--once", "--settle-ms", "0", "--claim-lease-ms", "1500"},
            worker_log(worker));
        ::unsetenv("PMC_WORKER_HOST");
        return process;
    }
    // name -> how many times the logs say it was archived.
    std::map<std::string, int> archive_counts() const {
        std::map<std::string, int> counts;
        const std::regex line(R"(archived (part\d+):)");
        for (int w = 0; w < k_workers; ++w) {
            const std::string text = worker_log_text(w);
            for (auto it = std::sregex_iterator(text.begin(), text.end(), line);
                 it != std::sregex_iterator(); ++it) {
                ++counts[(*it)[1]];
            }
        }
        return counts;
    }
    int archived_by(int worker) const {
        const std::string text = worker_log_text(worker);
        const std::regex line(R"(archived part\d+:)");
        return static_cast<int>(
            std::distance(std::sregex_iterator(text.begin(), text.end(), line), {}));
    }
    bool all_archived_in_catalog(const std::vector<std::string>& names) const {
        const auto entries = catalog_entries(catalog());
        return std::all_of(names.begin(), names.end(),
                           [&](const std::string& name) { return archived(entries, name); });
    }

  private:
    std::unique_ptr<storage::test::ScratchDatabase> m_database;  // PostgreSQL only
    storage::CatalogLocation m_catalog;
};

TEST_P(PmcdWorkersTest, ThreeWorkersOneKilledArchiveEveryFileExactlyOnce) {
    std::vector<std::string> names;
    for (int i = 0; i < k_files; ++i) {
        names.push_back("part" + std::to_string(i));
        write_mesh(synthetic::quad_torus(8 + i % 17, 6 + i % 5), root() / (names.back() + ".obj"));
    }
    const TreeSnapshot before = snapshot_tree(root());
    std::vector<std::unique_ptr<PmcdProcess>> workers;
    for (int w = 0; w < k_workers; ++w) {
        workers.push_back(start_worker(w));
    }
    // Killed once it has archived a few files and while the batch is far from done.
    const int victim = 0;
    ASSERT_TRUE(wait_until([&] { return archived_by(victim) >= 5; }, k_batch_timeout))
        << worker_log_text(victim);
    workers[victim]->signal(SIGKILL);
    ASSERT_EQ(workers[victim]->wait_exit(10s), 128 + SIGKILL);
    EXPECT_FALSE(all_archived_in_catalog(names))
        << "the batch ended before the kill; the test proves little";

    for (int w = 0; w < k_workers; ++w) {
        if (w != victim) {
            EXPECT_EQ(workers[w]->wait_exit(k_batch_timeout), 0) << worker_log_text(w);
            EXPECT_GT(archived_by(w), 0) << "worker " << w << " did nothing";
        }
    }
    EXPECT_TRUE(all_archived_in_catalog(names));
    const std::map<std::string, int> counts = archive_counts();
    for (const std::string& name : names) {
        const auto it = counts.find(name);
        EXPECT_EQ(it == counts.end() ? 0 : it->second, 1) << name;
    }
    EXPECT_EQ(catalog_entries(catalog()).size(), names.size());

    // A last worker finds nothing to do; its start-up cleanup removes what the killed one left
    // half-written in the store, after which the archive is consistent.
    const fs::path last_log = temp_path() / "last.log";
    EXPECT_EQ(run_pmcd({"--watch", root().string(), "--db", catalog_flag(), "--store",
                        store().string(), "--no-draco-baseline", "--once", "--settle-ms", "0"},
                       last_log, k_batch_timeout),
              0);
    const std::string last_text = file_text(last_log);
    EXPECT_NE(last_text.find("done: 0 archived, 0 failed"), std::string::npos) << last_text;
    expect_consistent_archive(catalog(), store());
    EXPECT_EQ(snapshot_tree(root()), before);
}

INSTANTIATE_TEST_SUITE_P(Backends, PmcdWorkersTest, PMC_CATALOG_BACKENDS);

}  // namespace
}  // namespace pmc::test

// Readers keep working while another process writes: a forked writer re-archives entries in a
// loop (new stream, new LOD table, old stream removed) while this process looks them up and
// reads their streams. Every read must see a consistent entry (its LOD table from the same
// generation as its stream) and succeed; none may wait long. Bounded in iterations and time.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <set>

#include "entry_builders.hpp"
#include "pmc/storage/archiver.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/fetch.hpp"
#include "pmc/storage/stream_store.hpp"
#include "temp_dir.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int k_models = 4;
constexpr int k_generations = 80;

// Generation g of a model: a stream of 64 + g bytes, each byte g % 251, with g % 4 + 1 LODs.
std::vector<std::uint8_t> stream_of(int generation) {
    return std::vector<std::uint8_t>(64 + static_cast<std::size_t>(generation),
                                     static_cast<std::uint8_t>(generation % 251));
}
std::vector<std::uint64_t> byte_ends_of(int generation) {
    const std::uint64_t size = 64 + static_cast<std::uint64_t>(generation);
    std::vector<std::uint64_t> ends;
    const int lods = generation % 4 + 1;
    for (int i = 1; i <= lods; ++i) {
        ends.push_back(size * static_cast<std::uint64_t>(i) / static_cast<std::uint64_t>(lods));
    }
    return ends;
}
std::string model_name(int model) {
    return "writers/model" + std::to_string(model);
}

// The child: its own connections (never one inherited across fork()). Exit code 0 on success.
[[noreturn]] void run_writer(const CatalogLocation& db, const std::filesystem::path& dir) {
    auto catalog = Catalog::open(db);
    auto store = StreamStore::open(dir);
    if (!catalog.ok() || !store.ok()) {
        ::_exit(10);
    }
    Archiver archiver(*catalog, *store);
    for (int generation = 1; generation <= k_generations; ++generation) {
        for (int model = 0; model < k_models; ++model) {
            const auto prepared = test::prepared_stream(
                model_name(model), "/src/m.off", stream_of(generation), byte_ends_of(generation));
            if (!archiver.commit(prepared).ok()) {
                ::_exit(11);
            }
        }
    }
    ::_exit(0);
}

class ConcurrentReaders : public test::CatalogBackendTest {};

TEST_P(ConcurrentReaders, ReadWhileAnotherProcessWrites) {
    const CatalogLocation db = catalog_location();
    const auto dir = temp_path() / "streams";
    auto opened = Catalog::open(db);
    ASSERT_TRUE(opened.ok());
    Catalog catalog = std::move(opened).value();
    StreamStore store = *StreamStore::open(dir);
    {
        Archiver archiver(catalog, store);
        for (int model = 0; model < k_models; ++model) {
            ASSERT_TRUE(archiver
                            .commit(test::prepared_stream(model_name(model), "/src/m.off",
                                                          stream_of(0), byte_ends_of(0)))
                            .ok());
        }
    }

    const pid_t writer = ::fork();
    ASSERT_GE(writer, 0);
    if (writer == 0) {
        run_writer(db, dir);
    }

    const LodChooser finest = [](const CatalogEntry& entry) -> Result<std::uint32_t> {
        return static_cast<std::uint32_t>(entry.lods.size() - 1);
    };
    std::set<int> generations_seen;
    int reads = 0, failures = 0;
    double slowest = 0;
    int status = 0;
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    bool writer_done = false;
    while (!writer_done && Clock::now() < deadline) {
        writer_done = ::waitpid(writer, &status, WNOHANG) == writer;
        for (int model = 0; model < k_models; ++model) {
            const auto start = Clock::now();
            // By unique suffix, as a user would type it.
            auto fetched = fetch_prefix(catalog, store, "model" + std::to_string(model), finest);
            slowest =
                std::max(slowest, std::chrono::duration<double>(Clock::now() - start).count());
            ++reads;
            if (!fetched.ok()) {
                ++failures;
                ADD_FAILURE() << fetched.error().message;
                continue;
            }
            // Consistency: LOD table, stream size and content are all of one generation.
            const int generation = fetched->prefix.front();
            generations_seen.insert(generation);
            EXPECT_EQ(fetched->bytes_read, fetched->entry.lods.back().byte_end);
            EXPECT_EQ(fetched->prefix, stream_of(generation));
            std::vector<std::uint64_t> ends;
            for (const LodRow& lod : fetched->entry.lods) {
                ends.push_back(lod.byte_end);
            }
            EXPECT_EQ(ends, byte_ends_of(generation));
        }
        auto listed = catalog.list();
        ASSERT_TRUE(listed.ok()) << listed.error().message;
        EXPECT_EQ(listed->size(), static_cast<std::size_t>(k_models));
    }
    if (!writer_done) {
        ::kill(writer, SIGKILL);
        ::waitpid(writer, &status, 0);
        FAIL() << "the writer did not finish in time";
    }
    ASSERT_TRUE(WIFEXITED(status)) << "writer died";
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_EQ(failures, 0);
    EXPECT_GT(reads, k_models);
    EXPECT_GT(generations_seen.size(), 1u) << "the reads did not overlap the writes";
    EXPECT_LT(slowest, 2.0) << "a reader was blocked";
    // In the end: the last generation, and no stream left that nothing references.
    const auto last = fetch_prefix(catalog, store, model_name(0), finest);
    ASSERT_TRUE(last.ok());
    EXPECT_EQ(last->prefix, stream_of(k_generations));
    EXPECT_EQ(store.locations()->size(), 1u);  // all models share the last generation's bytes
}

INSTANTIATE_TEST_SUITE_P(Backends, ConcurrentReaders, PMC_CATALOG_BACKENDS);

}  // namespace
}  // namespace pmc::storage

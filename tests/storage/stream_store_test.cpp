#include "pmc/storage/stream_store.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "entry_builders.hpp"
#include "pmc/storage/archiver.hpp"
#include "pmc/storage/catalog.hpp"
#include "temp_dir.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

std::vector<std::uint8_t> bytes_of(std::string_view text) {
    return std::vector<std::uint8_t>(text.begin(), text.end());
}

class StreamStoreTest : public pmc::test::TempDirTest {
  protected:
    StreamStore open_store(StreamStoreOptions options = {}) {
        auto store = StreamStore::open(temp_path() / "streams", std::move(options));
        EXPECT_TRUE(store.ok()) << store.error().message;
        return std::move(store).value();
    }
};

// The store beside a catalog of either backend.
class StreamStoreWithCatalog : public test::CatalogBackendTest {
  protected:
    StreamStore open_store(StreamStoreOptions options = {}) {
        auto store = StreamStore::open(temp_path() / "streams", std::move(options));
        EXPECT_TRUE(store.ok()) << store.error().message;
        return std::move(store).value();
    }
};

INSTANTIATE_TEST_SUITE_P(Backends, StreamStoreWithCatalog, PMC_CATALOG_BACKENDS);

TEST_F(StreamStoreTest, PutIsContentAddressedAndReadsBack) {
    StreamStore store = open_store();
    const auto stream = bytes_of("progressive mesh stream bytes");
    auto stored = store.put(stream);
    ASSERT_TRUE(stored.ok()) << stored.error().message;
    EXPECT_TRUE(StreamStore::is_location(stored->location));
    EXPECT_EQ(stored->bytes, stream.size());
    EXPECT_FALSE(stored->reused);
    EXPECT_EQ(*store.size_of(stored->location), stream.size());
    EXPECT_EQ(*store.read_prefix(stored->location, stream.size()), stream);

    auto again = store.put(stream);
    ASSERT_TRUE(again.ok());
    EXPECT_EQ(again->location, stored->location);
    EXPECT_TRUE(again->reused);
    EXPECT_NE(store.put(bytes_of("other bytes"))->location, stored->location);
    EXPECT_EQ(store.locations()->size(), 2u);
    EXPECT_TRUE(store.temporaries()->empty());
}

TEST_F(StreamStoreTest, ReadPrefixReadsExactlyTheAskedBytes) {
    StreamStore store = open_store();
    const auto stream = bytes_of("0123456789abcdefghij");
    const std::string location = store.put(stream)->location;
    for (std::uint64_t count = 0; count <= stream.size(); ++count) {
        std::uint64_t read = 12345;
        auto prefix = store.read_prefix(location, count, &read);
        ASSERT_TRUE(prefix.ok()) << prefix.error().message;
        EXPECT_EQ(read, count);
        EXPECT_EQ(*prefix, std::vector<std::uint8_t>(stream.begin(), stream.begin() + count));
    }
    auto beyond = store.read_prefix(location, stream.size() + 1);
    ASSERT_FALSE(beyond.ok());
    EXPECT_EQ(beyond.error().code, ErrorCode::truncated_stream);
}

TEST_F(StreamStoreTest, RefusesLocationsOutsideTheStore) {
    StreamStore store = open_store();
    EXPECT_EQ(store.read_prefix("../catalog.sqlite", 1).error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(store.remove("/etc/passwd").error().code, ErrorCode::invalid_argument);
    EXPECT_FALSE(StreamStore::is_location("0123456789ABCDEF0123456789abcdef.pmc"));
    EXPECT_TRUE(StreamStore::is_location(test::fake_location(7)));
    EXPECT_EQ(store.read_prefix(test::fake_location(7), 1).error().code, ErrorCode::not_found);
}

TEST_F(StreamStoreTest, DamagedFileWithTheSameNameIsReplaced) {
    StreamStore store = open_store();
    const auto stream = bytes_of("the real stream");
    const std::string location = store.put(stream)->location;
    {
        std::ofstream damage(store.path_of(location), std::ios::binary | std::ios::trunc);
        damage << "the real strea!";
    }
    auto again = store.put(stream);
    ASSERT_TRUE(again.ok());
    EXPECT_FALSE(again->reused);
    EXPECT_EQ(*store.read_prefix(location, stream.size()), stream);
}

// A write interrupted before the rename (a crash, simulated by the fault-injection hook) leaves
// only a temporary file: no final stream, and the catalog row that would have pointed at it is
// never committed. Cleanup then removes the debris and keeps what is referenced.
TEST_P(StreamStoreWithCatalog, InterruptedWriteLeavesNothingReferenced) {
    auto opened = Catalog::open(catalog_location());
    ASSERT_TRUE(opened.ok()) << opened.error().message;
    Catalog catalog = std::move(opened).value();
    StreamStore good_store = open_store();
    const auto kept = bytes_of("a stream that is referenced");
    const std::string kept_location = good_store.put(kept)->location;
    ASSERT_TRUE(catalog.upsert(test::archived_entry("kept", {kept.size()}, kept_location)).ok());
    const std::string orphan_location = good_store.put(bytes_of("an orphan"))->location;

    bool crashed = false;
    StreamStoreOptions crashing;
    crashing.before_rename = [&](const std::filesystem::path& temporary) -> Status {
        crashed = true;
        EXPECT_TRUE(std::filesystem::exists(temporary));
        return make_error(ErrorCode::io_error, "simulated crash before rename");
    };
    StreamStore store = open_store(crashing);
    const auto stream = bytes_of("a new stream that never lands");
    {
        // Archiver::commit's order: write lock, durable stream, then the row.
        auto transaction = catalog.begin_write();
        ASSERT_TRUE(transaction.ok());
        auto stored = store.put(stream);
        ASSERT_FALSE(stored.ok());
        EXPECT_EQ(stored.error().message, "simulated crash before rename");
        // No commit: the destructor rolls back.
    }
    EXPECT_TRUE(crashed);
    ASSERT_EQ(store.temporaries()->size(), 1u);
    EXPECT_EQ(store.locations()->size(), 2u);  // kept + orphan; nothing for the new stream
    EXPECT_FALSE(catalog.get("new")->has_value());

    Archiver archiver(catalog, store);
    auto report = archiver.remove_unreferenced_streams();
    ASSERT_TRUE(report.ok()) << report.error().message;
    EXPECT_EQ(report->removed_temporaries.size(), 1u);
    EXPECT_EQ(report->removed_streams, std::vector<std::string>{orphan_location});
    EXPECT_TRUE(store.temporaries()->empty());
    EXPECT_EQ(*store.locations(), std::vector<std::string>{kept_location});
    EXPECT_EQ(*store.read_prefix(kept_location, kept.size()), kept);
    const auto referenced = catalog.referenced_locations();
    ASSERT_TRUE(referenced.ok());
    for (const std::string& location : *referenced) {
        EXPECT_TRUE(store.contains(location)) << location;
    }
}

TEST_F(StreamStoreTest, CleanupLeavesForeignFilesAlone) {
    StreamStore store = open_store();
    { std::ofstream(store.directory() / "README") << "not a stream"; }
    auto report = store.remove_unreferenced({});
    ASSERT_TRUE(report.ok());
    EXPECT_TRUE(report->removed_streams.empty());
    EXPECT_TRUE(std::filesystem::exists(store.directory() / "README"));
}

}  // namespace
}  // namespace pmc::storage

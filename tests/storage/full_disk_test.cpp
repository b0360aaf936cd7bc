// A catalog on a file system with no space left: SQLite words it "disk I/O error" when a WAL
// write or a shared-memory resize fails with ENOSPC, and that is what pmc used to say (issue
// #18, defect 7). The error is ErrorCode::no_space and says "No space left on device"; the
// catalog keeps its last committed state and takes the entry once there is room again.
#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "entry_builders.hpp"
#include "pmc/storage/archiver.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/stream_store.hpp"
#include "temp_dir.hpp"
#include "tmpfs_mount.hpp"

namespace pmc::storage {
namespace {

// SQLite only: it fills a small tmpfs under the catalog file; a server's disk is not ours to fill.
using FullDisk = pmc::test::TempDirTest;

TEST_F(FullDisk, ACatalogThatCannotGrowSaysNoSpaceAndKeepsItsLastState) {
    std::string why;
    auto disk = pmc::test::TmpfsMount::mount(temp_path() / "disk", 1 << 20, why);
    if (!disk)
        GTEST_SKIP() << "no small file system to fill: " << why;
    auto catalog = Catalog::open(disk->path() / "catalog.sqlite");
    ASSERT_TRUE(catalog.ok()) << catalog.error().message;
    auto store = StreamStore::open(temp_path() / "streams");  // elsewhere: only SQLite is short
    ASSERT_TRUE(store.ok());
    Archiver archiver(*catalog, *store);
    ASSERT_TRUE(
        archiver.commit(test::prepared_stream("first", "/a/first.off", {1, 2, 3}, {3})).ok());

    const auto filler = disk->fill("filler");
    // Many LOD rows: more pages than the WAL has room for.
    std::vector<std::uint64_t> ends(20000);
    std::iota(ends.begin(), ends.end(), 1);
    std::vector<std::uint8_t> bytes(ends.size(), 7);
    const auto full =
        archiver.commit(test::prepared_stream("second", "/a/second.off", bytes, ends));
    ASSERT_FALSE(full.ok());
    EXPECT_EQ(full.error().code, ErrorCode::no_space) << full.error().message;
    EXPECT_NE(full.error().message.find("No space left on device"), std::string::npos)
        << full.error().message;
    EXPECT_TRUE(catalog->get("first")->has_value());
    EXPECT_FALSE(catalog->get("second")->has_value());

    std::filesystem::remove(filler);
    // The stream written before the catalog refused is unreferenced: cleanup takes it.
    const auto cleanup = archiver.remove_unreferenced_streams();
    ASSERT_TRUE(cleanup.ok()) << cleanup.error().message;
    EXPECT_EQ(cleanup->removed_streams.size(), 1u);
    const auto retried =
        archiver.commit(test::prepared_stream("second", "/a/second.off", bytes, ends));
    ASSERT_TRUE(retried.ok()) << retried.error().message;
    EXPECT_EQ(catalog->get("second")->value().lods.size(), ends.size());
}

}  // namespace
}  // namespace pmc::storage

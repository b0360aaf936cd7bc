#include "pmc/storage/catalog.hpp"

#include <gtest/gtest.h>

#include "entry_builders.hpp"
#include "temp_dir.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

using test::archived_entry;
using test::fake_location;

class CatalogTest : public test::CatalogBackendTest {
  protected:
    void SetUp() override {
        CatalogBackendTest::SetUp();
        if (IsSkipped())
            return;
        auto opened = Catalog::open(catalog_location());
        ASSERT_TRUE(opened.ok()) << opened.error().message;
        m_catalog.emplace(std::move(opened).value());
    }
    Catalog& catalog() { return *m_catalog; }

    void add(const CatalogEntry& entry) {
        auto upserted = catalog().upsert(entry);
        ASSERT_TRUE(upserted.ok()) << upserted.error().message;
    }

    CatalogEntry get(const std::string& name) {
        auto entry = catalog().get(name);
        EXPECT_TRUE(entry.ok() && entry->has_value()) << name;
        return entry.ok() && entry->has_value() ? **entry : CatalogEntry{};
    }

  private:
    std::optional<Catalog> m_catalog;
};

TEST_P(CatalogTest, UpsertStoresEveryField) {
    const CatalogEntry entry = archived_entry("statues/lion", {100, 250, 900}, fake_location(1));
    add(entry);
    CatalogEntry back = get("statues/lion");
    EXPECT_GT(back.id, 0);
    EXPECT_GT(back.updated_at, 0);
    EXPECT_EQ(back.source_path, entry.source_path);
    EXPECT_EQ(back.stamp, entry.stamp);
    EXPECT_EQ(back.input_format, "off");
    EXPECT_EQ(back.vertices, 30u);
    EXPECT_EQ(back.faces, 60u);
    EXPECT_EQ(back.degree_histogram, "3:10;4:20");
    EXPECT_EQ(back.encoder_options, entry.encoder_options);
    EXPECT_EQ(back.status, EntryStatus::archived);
    EXPECT_EQ(back.error, "");
    EXPECT_EQ(back.stream, entry.stream);
    EXPECT_EQ(back.draco_bytes, 777u);
    EXPECT_EQ(back.draco_encode_seconds, 0.25);
    EXPECT_EQ(back.draco_decode_seconds, 0.125);
    EXPECT_EQ(back.encode_seconds, 1.5);
    EXPECT_EQ(back.total_seconds, 2.5);
    EXPECT_EQ(back.lods, entry.lods);
}

TEST_P(CatalogTest, NotKeptItemsRoundTripAndFollowTheStream) {
    CatalogEntry entry = archived_entry("cup", {100, 900}, fake_location(1));
    entry.not_kept = {"OBJ normals (vn, 1,234 lines)", "OBJ groups (g, 1 line)",
                      "PLY vertex property red (uchar)"};
    add(entry);
    EXPECT_EQ(get("cup").not_kept, entry.not_kept);
    // A failed re-archive keeps the previous stream, and with it what that stream lacks.
    CatalogEntry failed;
    failed.name = "cup";
    failed.source_path = "/archive/cup.obj";
    failed.status = EntryStatus::failed;
    failed.error = "/archive/cup.obj: line 3: bad";
    failed.not_kept = {"OBJ texture coordinates (vt, 2 lines)"};
    ASSERT_TRUE(catalog().record_failure(failed).ok());
    EXPECT_EQ(get("cup").not_kept, entry.not_kept);
    // A re-archive of a source that now holds everything clears the list.
    add(archived_entry("cup", {100, 900}, fake_location(1)));
    EXPECT_TRUE(get("cup").not_kept.empty());
    ASSERT_EQ(catalog().list()->size(), 1u);
}

TEST_P(CatalogTest, ReplaceKeepsTheIdAndReturnsTheOldLocation) {
    add(archived_entry("lion", {100, 900}, fake_location(1)));
    const std::int64_t id = get("lion").id;
    auto replaced = catalog().upsert(archived_entry("lion", {50, 60, 70}, fake_location(2)));
    ASSERT_TRUE(replaced.ok()) << replaced.error().message;
    EXPECT_EQ(*replaced, fake_location(1));
    const CatalogEntry back = get("lion");
    EXPECT_EQ(back.id, id);
    EXPECT_EQ(back.lods.size(), 3u);
    EXPECT_EQ(back.stream->location, fake_location(2));
    // Same location again: nothing to remove.
    auto same = catalog().upsert(archived_entry("lion", {50, 60, 70}, fake_location(2)));
    ASSERT_TRUE(same.ok());
    EXPECT_FALSE(same->has_value());
    EXPECT_EQ(*catalog().database().query_int("SELECT count(*) FROM lods"), 3);
}

TEST_P(CatalogTest, RejectsInconsistentLodTables) {
    CatalogEntry entry = archived_entry("bad", {100, 200}, fake_location(1));
    entry.lods[1].byte_end = 100;  // not increasing
    EXPECT_EQ(catalog().upsert(entry).error().code, ErrorCode::invalid_argument);
    entry = archived_entry("bad", {100, 200}, fake_location(1));
    entry.stream->bytes = 300;  // the last LOD must end the stream
    EXPECT_EQ(catalog().upsert(entry).error().code, ErrorCode::invalid_argument);
    entry = archived_entry("bad", {100}, fake_location(1));
    entry.stream.reset();
    EXPECT_EQ(catalog().upsert(entry).error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(catalog().entry_count_hint(), 0u);
}

TEST_P(CatalogTest, FailedReArchiveKeepsThePreviousStream) {
    add(archived_entry("lion", {100, 900}, fake_location(1)));
    CatalogEntry failed;
    failed.name = "lion";
    failed.source_path = "/archive/lion.off";
    failed.stamp = SourceStamp{99, 5, 6};
    failed.input_format = "off";
    failed.status = EntryStatus::failed;
    failed.error = "/archive/lion.off: line 7: face 3 repeats vertex 2";
    ASSERT_TRUE(catalog().record_failure(failed).ok());
    const CatalogEntry back = get("lion");
    EXPECT_EQ(back.status, EntryStatus::failed);
    EXPECT_EQ(back.error, failed.error);
    EXPECT_EQ(back.stamp, failed.stamp);  // the failed source is not retried until it changes
    ASSERT_TRUE(back.has_stream());
    EXPECT_EQ(back.stream->location, fake_location(1));
    EXPECT_EQ(back.stream->source_bytes, 1234u);  // of the source the kept stream came from
    EXPECT_EQ(back.lods.size(), 2u);
    EXPECT_EQ(back.vertices, 20u);
    EXPECT_TRUE(*catalog().references(fake_location(1)));
}

TEST_P(CatalogTest, FailureWithoutPreviousStreamHasNoStream) {
    CatalogEntry failed;
    failed.name = "broken";
    failed.source_path = "/archive/broken.obj";
    failed.input_format = "obj";
    failed.status = EntryStatus::failed;
    failed.error = "non-manifold edge 3-4";
    ASSERT_TRUE(catalog().record_failure(failed).ok());
    const CatalogEntry back = get("broken");
    EXPECT_EQ(back.status, EntryStatus::failed);
    EXPECT_FALSE(back.has_stream());
    EXPECT_TRUE(back.lods.empty());
    // A later success replaces it.
    add(archived_entry("broken", {10}, fake_location(3)));
    EXPECT_EQ(get("broken").status, EntryStatus::archived);
    EXPECT_EQ(get("broken").error, "");
}

TEST_P(CatalogTest, FindsByExactNameOrUniqueSuffix) {
    add(archived_entry("statues/lion", {10}, fake_location(1)));
    add(archived_entry("statues/lioness", {10}, fake_location(2)));
    add(archived_entry("animals/cat", {10}, fake_location(3)));
    add(archived_entry("cat", {10}, fake_location(4)));
    EXPECT_EQ(catalog().find("statues/lion")->name, "statues/lion");
    EXPECT_EQ(catalog().find("lion")->name, "statues/lion");
    EXPECT_EQ(catalog().find("lioness")->name, "statues/lioness");
    // The exact name wins over the suffix match.
    EXPECT_EQ(catalog().find("cat")->name, "cat");
    // Suffixes only at a '/' boundary.
    EXPECT_FALSE(catalog().find("ion").ok());
    EXPECT_EQ(catalog().find("lion")->lods.size(), 1u);
    // A suffix of several components, and one whose first component is cut mid-way.
    add(archived_entry("campaign/site1/scan7", {10}, fake_location(5)));
    add(archived_entry("campaign/site11/scan7", {10}, fake_location(6)));
    EXPECT_EQ(catalog().find("site1/scan7")->name, "campaign/site1/scan7");
    EXPECT_EQ(catalog().find("n/site11/scan7").error().code, ErrorCode::not_found);
    EXPECT_FALSE(catalog().find("scan7").ok());  // two names end with it
}

TEST_P(CatalogTest, AmbiguousSuffixListsTheCandidates) {
    add(archived_entry("statues/lion", {10}, fake_location(1)));
    add(archived_entry("garden/lion", {10}, fake_location(2)));
    auto found = catalog().find("lion");
    ASSERT_FALSE(found.ok());
    EXPECT_EQ(found.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(found.error().message.find("ambiguous"), std::string::npos);
    EXPECT_NE(found.error().message.find("garden/lion"), std::string::npos);
    EXPECT_NE(found.error().message.find("statues/lion"), std::string::npos);
}

TEST_P(CatalogTest, UnknownNameSuggestsCloseMatches) {
    add(archived_entry("statues/lion", {10}, fake_location(1)));
    add(archived_entry("statues/horse", {10}, fake_location(2)));
    add(archived_entry("bunny", {10}, fake_location(3)));
    auto found = catalog().find("loin");
    ASSERT_FALSE(found.ok());
    EXPECT_EQ(found.error().code, ErrorCode::not_found);
    EXPECT_NE(found.error().message.find("did you mean: statues/lion"), std::string::npos)
        << found.error().message;
    EXPECT_EQ(found.error().message.find("bunny"), std::string::npos);
    auto close = catalog().close_matches("statues/hors");
    ASSERT_TRUE(close.ok());
    ASSERT_FALSE(close->empty());
    EXPECT_EQ(close->front(), "statues/horse");
    auto nothing = catalog().find("zzzzzzzzzz");
    ASSERT_FALSE(nothing.ok());
    EXPECT_EQ(nothing.error().message.find("did you mean"), std::string::npos);
}

TEST_P(CatalogTest, ListIsOrderedByNameWithoutLods) {
    add(archived_entry("b", {10}, fake_location(1)));
    add(archived_entry("a", {10, 20}, fake_location(2)));
    auto entries = catalog().list();
    ASSERT_TRUE(entries.ok());
    ASSERT_EQ(entries->size(), 2u);
    EXPECT_EQ((*entries)[0].name, "a");
    EXPECT_EQ((*entries)[1].name, "b");
    EXPECT_TRUE((*entries)[0].lods.empty());
}

TEST_P(CatalogTest, BudgetPicksTheFinestLodThatFits) {
    add(archived_entry("m", {100, 250, 900}, fake_location(1)));
    const std::int64_t id = get("m").id;
    auto lod_for = [&](std::uint64_t budget) -> std::optional<std::uint32_t> {
        auto lod = catalog().lod_within_budget(id, budget);
        EXPECT_TRUE(lod.ok());
        return lod.ok() && lod->has_value() ? std::optional((*lod)->index) : std::nullopt;
    };
    EXPECT_EQ(lod_for(250), 1u);           // exactly at a byte end
    EXPECT_EQ(lod_for(249), 0u);           // one byte below
    EXPECT_EQ(lod_for(100), 0u);           // exactly the base mesh
    EXPECT_EQ(lod_for(99), std::nullopt);  // below the base mesh
    EXPECT_EQ(lod_for(0), std::nullopt);
    EXPECT_EQ(lod_for(900), 2u);
    EXPECT_EQ(lod_for(UINT64_MAX), 2u);
}

TEST_P(CatalogTest, RemoveDropsTheEntryAndItsLods) {
    add(archived_entry("m", {100, 250}, fake_location(1)));
    auto removed = catalog().remove("m");
    ASSERT_TRUE(removed.ok());
    EXPECT_EQ(*removed, fake_location(1));
    EXPECT_EQ(*catalog().database().query_int("SELECT count(*) FROM lods"), 0);
    EXPECT_EQ(catalog().remove("m").error().code, ErrorCode::not_found);
}

TEST_P(CatalogTest, ReferencesAcrossEntriesSharingAStream) {
    add(archived_entry("a", {10}, fake_location(1)));
    add(archived_entry("b", {10}, fake_location(1)));
    add(archived_entry("c", {10}, fake_location(2)));
    EXPECT_EQ(*catalog().referenced_locations(),
              (std::vector<std::string>{fake_location(1), fake_location(2)}));
    ASSERT_TRUE(catalog().remove("a").ok());
    EXPECT_TRUE(*catalog().references(fake_location(1)));
    ASSERT_TRUE(catalog().remove("b").ok());
    EXPECT_FALSE(*catalog().references(fake_location(1)));
}

TEST_P(CatalogTest, UncommittedWriteTransactionLeavesNothing) {
    {
        auto transaction = catalog().begin_write();
        ASSERT_TRUE(transaction.ok());
        add(archived_entry("a", {10}, fake_location(1)));
        // Destroyed without commit: rolled back, savepoint and all.
    }
    EXPECT_FALSE(catalog().get("a")->has_value());
}

TEST_P(CatalogTest, RecordsTheStoreDirectory) {
    EXPECT_FALSE(catalog().recorded_store()->has_value());
    ASSERT_TRUE(catalog().record_store("/var/lib/pmc/streams").ok());
    EXPECT_EQ(**catalog().recorded_store(), "/var/lib/pmc/streams");
}

TEST(DegreeHistogram, FormatsAndParses) {
    std::vector<std::uint64_t> histogram(9, 0);
    histogram[3] = 120;
    histogram[4] = 800;
    histogram[8] = 1;
    EXPECT_EQ(format_degree_histogram(histogram), "3:120;4:800;8:1");
    EXPECT_EQ(*parse_degree_histogram("3:120;4:800;8:1"), histogram);
    EXPECT_TRUE(parse_degree_histogram("")->empty());
    EXPECT_FALSE(parse_degree_histogram("3:").ok());
    EXPECT_FALSE(parse_degree_histogram("x:1").ok());
}

INSTANTIATE_TEST_SUITE_P(Backends, CatalogTest, PMC_CATALOG_BACKENDS);

}  // namespace
}  // namespace pmc::storage

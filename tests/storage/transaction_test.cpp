// What a transaction means, on both backends (transaction.hpp): writers one at a time, waiting
// up to the busy timeout; a read transaction a snapshot; nested transactions savepoints; and a
// failed statement never committed.
#include "pmc/storage/transaction.hpp"

#include <gtest/gtest.h>

#include <chrono>

#include "entry_builders.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/database.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

using test::archived_entry;
using test::fake_location;

class Transactions : public test::CatalogBackendTest {
  protected:
    Catalog open(int busy_timeout_ms = 5000) {
        CatalogOptions options;
        options.busy_timeout_ms = busy_timeout_ms;
        auto catalog = Catalog::open(catalog_location(), options);
        EXPECT_TRUE(catalog.ok()) << catalog.error().message;
        return std::move(catalog).value();
    }
};

INSTANTIATE_TEST_SUITE_P(Backends, Transactions, PMC_CATALOG_BACKENDS);

TEST_P(Transactions, OneWriterAtATimeTheOtherWaitsUpToTheBusyTimeout) {
    Catalog first = open();
    Catalog second = open(300);
    auto holding = first.begin_write();
    ASSERT_TRUE(holding.ok()) << holding.error().message;
    const auto start = std::chrono::steady_clock::now();
    auto waiting = second.begin_write();
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_FALSE(waiting.ok()) << "a second writer got the lock while the first held it";
    EXPECT_GE(waited, 0.25);
    EXPECT_LT(waited, 3.0);
    EXPECT_FALSE(second.database().in_transaction());  // nothing left half-open
    ASSERT_TRUE(first.upsert(archived_entry("a", {10}, fake_location(1))).ok());
    ASSERT_TRUE(holding->commit().ok());
    // Free again; and the second writer sees the first's commit.
    auto now_free = second.begin_write();
    ASSERT_TRUE(now_free.ok()) << now_free.error().message;
    EXPECT_TRUE(second.get("a")->has_value());
    ASSERT_TRUE(now_free->commit().ok());
}

TEST_P(Transactions, AReadTransactionIsASnapshot) {
    Catalog writer = open();
    Catalog reader = open();
    ASSERT_TRUE(writer.upsert(archived_entry("a", {10}, fake_location(1))).ok());
    auto snapshot = reader.begin_read();
    ASSERT_TRUE(snapshot.ok()) << snapshot.error().message;
    ASSERT_EQ(reader.list()->size(), 1u);
    ASSERT_TRUE(writer.upsert(archived_entry("b", {10}, fake_location(2))).ok());
    EXPECT_EQ(reader.list()->size(), 1u) << "the snapshot saw a later commit";
    ASSERT_TRUE(snapshot->commit().ok());
    EXPECT_EQ(reader.list()->size(), 2u);
}

TEST_P(Transactions, ANestedTransactionIsASavepoint) {
    Catalog catalog = open();
    auto outer = catalog.begin_write();
    ASSERT_TRUE(outer.ok());
    ASSERT_TRUE(catalog.upsert(archived_entry("kept", {10}, fake_location(1))).ok());
    {
        auto inner = catalog.begin_write();
        ASSERT_TRUE(inner.ok());
        ASSERT_TRUE(catalog.upsert(archived_entry("dropped", {10}, fake_location(2))).ok());
        // Rolled back by its destructor; the outer transaction goes on.
    }
    ASSERT_TRUE(outer->commit().ok());
    EXPECT_TRUE(catalog.get("kept")->has_value());
    EXPECT_FALSE(catalog.get("dropped")->has_value());
}

TEST_P(Transactions, AFailedStatementIsNeverCommitted) {
    Catalog catalog = open();
    auto transaction = catalog.begin_write();
    ASSERT_TRUE(transaction.ok());
    ASSERT_TRUE(catalog.upsert(archived_entry("a", {10}, fake_location(1))).ok());
    // A LOD row for no mesh: refused by the foreign key.
    EXPECT_FALSE(catalog.database().execute("INSERT INTO lods VALUES (4242, 0, 10, 1, 1)").ok());
    const Status committed = transaction->commit();
    if (committed.ok()) {
        // SQLite undoes only the failed statement: what came before it commits.
        EXPECT_TRUE(catalog.get("a")->has_value());
    } else {
        // PostgreSQL aborts the whole transaction: nothing of it is kept.
        EXPECT_FALSE(catalog.get("a")->has_value());
    }
    EXPECT_EQ(committed.ok(), !is_postgres());
    EXPECT_FALSE(catalog.database().in_transaction());
    auto count = catalog.database().query_int("SELECT count(*) FROM lods WHERE mesh_id = 4242");
    ASSERT_TRUE(count.ok());
    EXPECT_EQ(*count, 0);
}

}  // namespace
}  // namespace pmc::storage

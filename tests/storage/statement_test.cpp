// The Statement API behaves alike on both backends: placeholders (PostgreSQL rewrites them),
// values that must read back exactly, NULLs and reset().
#include "pmc/storage/statement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pmc/storage/database.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

class Statements : public test::CatalogBackendTest {
  protected:
    void SetUp() override {
        CatalogBackendTest::SetUp();
        if (IsSkipped())
            return;
        auto db = Database::open(catalog_location());
        ASSERT_TRUE(db.ok()) << db.error().message;
        m_db.emplace(std::move(db).value());
        ASSERT_TRUE(m_db->execute("CREATE TABLE t (i BIGINT, d DOUBLE PRECISION, s TEXT)").ok());
    }
    Database& db() { return *m_db; }

    std::optional<Database> m_db;
};

INSTANTIATE_TEST_SUITE_P(Backends, Statements, PMC_CATALOG_BACKENDS);

TEST_P(Statements, PlaceholdersInsideLiteralsAreText) {
    auto select = db().prepare(
        "SELECT length('it''s ?1 or ?') + ?1, '?' || ?2, \"s\" FROM "
        "(SELECT 'x' AS s) AS \"q?\"");
    ASSERT_TRUE(select.ok()) << select.error().message;
    select->bind(1, 100).bind(2, "?");
    ASSERT_TRUE(*select->step());
    EXPECT_EQ(select->column_int(0), 112);  // 12 characters
    EXPECT_EQ(select->column_text(1), "??");
    EXPECT_EQ(select->column_text(2), "x");
}

TEST_P(Statements, BarePlaceholdersNumberOnFromTheLargest) {
    auto select = db().prepare("SELECT ?2 - ?1, ?");  // the bare one is ?3, as in SQLite
    ASSERT_TRUE(select.ok());
    select->bind(1, 1).bind(2, 10).bind(3, "third");
    ASSERT_TRUE(*select->step());
    EXPECT_EQ(select->column_int(0), 9);
    EXPECT_EQ(select->column_text(1), "third");
}

TEST_P(Statements, ValuesReadBackExactly) {
    const std::int64_t big = std::numeric_limits<std::int64_t>::max();
    const double values[] = {0.1,
                             1.0 / 3.0,
                             1e-300,
                             -2.5e300,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};
    const std::string text = "quote ' double \" backslash \\ and UTF-8 \xc3\xa9\xe2\x82\xac";
    auto insert = db().prepare("INSERT INTO t (i, d, s) VALUES (?1, ?2, ?3)");
    ASSERT_TRUE(insert.ok());
    for (const double value : values) {
        insert->reset();
        insert->bind(1, big).bind(2, value).bind(3, text);
        ASSERT_TRUE(insert->run().ok());
    }
    auto select = db().prepare("SELECT i, d, s FROM t");
    ASSERT_TRUE(select.ok());
    for (const double value : values) {
        ASSERT_TRUE(*select->step());
        EXPECT_EQ(select->column_int(0), big);
        EXPECT_EQ(select->column_double(1), value);
        EXPECT_EQ(select->column_text(2), text);
    }
    EXPECT_FALSE(*select->step());
}

TEST_P(Statements, NullsAndResetClearingTheBindings) {
    auto insert = db().prepare("INSERT INTO t (i, d, s) VALUES (?1, ?2, ?3)");
    ASSERT_TRUE(insert.ok());
    insert->bind(1, 7).bind(2, 0.5).bind(3, "kept");
    ASSERT_TRUE(insert->run().ok());
    insert->reset();
    insert->bind(1, 8).bind_null(2);  // ?3 left unbound after reset(): NULL
    ASSERT_TRUE(insert->run().ok());
    auto select = db().prepare("SELECT i, d, s FROM t ORDER BY i");
    ASSERT_TRUE(select.ok());
    ASSERT_TRUE(*select->step());
    EXPECT_EQ(select->column_optional_text(2), "kept");
    ASSERT_TRUE(*select->step());
    EXPECT_EQ(select->column_int(0), 8);
    EXPECT_FALSE(select->column_optional_double(1).has_value());
    EXPECT_FALSE(select->column_optional_text(2).has_value());
}

TEST_P(Statements, AnErrorNamesTheCatalogAndTheStatement) {
    auto select = db().prepare("SELECT no_such_column FROM t");
    Result<bool> stepped = select.ok() ? select->step() : Result<bool>(select.error());
    ASSERT_FALSE(stepped.ok());
    EXPECT_NE(stepped.error().message.find(catalog_location().display()), std::string::npos)
        << stepped.error().message;
    EXPECT_NE(stepped.error().message.find("no_such_column"), std::string::npos)
        << stepped.error().message;
}

}  // namespace
}  // namespace pmc::storage

#include "pmc/storage/schema.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "pmc/storage/catalog.hpp"
#include "pmc/storage/database.hpp"
#include "pmc/storage/statement.hpp"
#include "temp_dir.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

// The few places where the tests look at the schema itself, spelled per backend.
bool has_column(Database& db, const std::string& table, const std::string& column) {
    const std::string sql =
        db.kind() == DatabaseKind::sqlite
            ? "SELECT count(*) FROM pragma_table_info('" + table + "') WHERE name = '" + column +
                  "'"
            : "SELECT count(*) FROM information_schema.columns WHERE table_schema = "
              "current_schema() AND table_name = '" +
                  table + "' AND column_name = '" + column + "'";
    auto count = db.query_int(sql);
    return count.ok() && *count == 1;
}

bool has_relation(Database& db, const std::string& name) {
    auto count =
        db.query_int(db.kind() == DatabaseKind::sqlite
                         ? "SELECT count(*) FROM sqlite_schema WHERE name = '" + name + "'"
                         : "SELECT count(*) FROM pg_class WHERE oid = to_regclass('" + name + "')");
    return count.ok() && *count == 1;
}

Status force_schema_version(Database& db, int version) {
    return db.execute(db.kind() == DatabaseKind::sqlite
                          ? "PRAGMA user_version = " + std::to_string(version)
                          : "UPDATE pmc_schema SET version = " + std::to_string(version));
}

class Schema : public test::CatalogBackendTest {
  protected:
    Database open_database() {
        auto db = Database::open(catalog_location());
        EXPECT_TRUE(db.ok()) << db.error().message;
        return std::move(db).value();
    }
};

INSTANTIATE_TEST_SUITE_P(Backends, Schema, PMC_CATALOG_BACKENDS);

// SQLite only: WAL mode and PRAGMAs are SQLite's.
using SqliteSchema = pmc::test::TempDirTest;

TEST_F(SqliteSchema, OpenSetsWalForeignKeysAndBusyTimeout) {
    auto opened = Database::open(temp_path() / "catalog.sqlite");
    ASSERT_TRUE(opened.ok()) << opened.error().message;
    Database& db = *opened;
    auto mode = db.prepare("PRAGMA journal_mode");
    ASSERT_TRUE(mode.ok());
    ASSERT_TRUE(mode->step().ok());
    EXPECT_EQ(mode->column_text(0), "wal");
    EXPECT_EQ(*db.query_int("PRAGMA foreign_keys"), 1);
    EXPECT_EQ(*db.query_int("PRAGMA busy_timeout"), 5000);
}

TEST_P(Schema, FreshDatabaseIsCreatedAtTheCurrentVersion) {
    Database db = open_database();
    EXPECT_EQ(*schema_version(db), 0);
    ASSERT_TRUE(migrate(db).ok());
    EXPECT_EQ(*schema_version(db), k_schema_version);
    EXPECT_TRUE(has_column(db, "meshes", "draco_decode_seconds"));
    EXPECT_TRUE(has_column(db, "lods", "byte_end"));
    EXPECT_TRUE(has_relation(db, "meta"));
    EXPECT_FALSE(has_relation(db, "no_such_table"));
    // Idempotent.
    ASSERT_TRUE(migrate(db).ok());
    EXPECT_EQ(*schema_version(db), k_schema_version);
}

TEST_P(Schema, VersionFiveAddsTheClaimsTable) {
    Database db = open_database();
    ASSERT_TRUE(migrate(db, 4).ok());
    EXPECT_FALSE(has_relation(db, "claims"));
    ASSERT_TRUE(migrate(db, 5).ok());
    EXPECT_EQ(*schema_version(db), 5);
    for (const char* column : {"source_path", "worker", "expires_at"})
        EXPECT_TRUE(has_column(db, "claims", column)) << column;
    // The path is the key; expiry times are unix milliseconds, beyond 32 bits.
    ASSERT_TRUE(
        db.execute("INSERT INTO claims VALUES ('/a/lion.obj', 'h:1:x', 1766361600000)").ok());
    EXPECT_FALSE(db.execute("INSERT INTO claims VALUES ('/a/lion.obj', 'h:2:y', 1)").ok());
    EXPECT_FALSE(db.execute("INSERT INTO claims (source_path, worker) VALUES ('/b', 'w')").ok());
    EXPECT_EQ(*db.query_int("SELECT expires_at FROM claims"), 1766361600000);
}

TEST_P(Schema, VersionSixIndexesEachNameByItsLastComponent) {
    Database db = open_database();
    ASSERT_TRUE(migrate(db, 6).ok());
    EXPECT_EQ(*schema_version(db), 6);
    // The expression the index is on, evaluated by the backend, against the same split in C++.
    for (const std::string name :
         {"lion", "statues/lion", "a/b/c/d", "m\xc3\xa9sh/\xc3\xa9t\xc3\xa9", "x.y/z-w_v"}) {
        auto select = db.prepare("SELECT " + std::string(k_leaf_expression) +
                                 " FROM (SELECT ?1 AS name) AS t");
        ASSERT_TRUE(select.ok()) << select.error().message;
        select->bind(1, name);
        ASSERT_TRUE(*select->step());
        EXPECT_EQ(select->column_text(0), name.substr(name.rfind('/') + 1)) << name;
    }
    // A lookup by last component uses the index, not a scan of every name.
    std::string plan;
    if (is_postgres()) {
        ASSERT_TRUE(db.execute("SET enable_seqscan = off").ok());
        auto explain = db.prepare("EXPLAIN SELECT name FROM meshes WHERE " +
                                  std::string(k_leaf_expression) + " = 'lion'");
        ASSERT_TRUE(explain.ok()) << explain.error().message;
        while (*explain->step())
            plan += explain->column_text(0) + "\n";
    } else {
        auto explain = db.prepare("EXPLAIN QUERY PLAN SELECT name FROM meshes WHERE " +
                                  std::string(k_leaf_expression) + " = 'lion'");
        ASSERT_TRUE(explain.ok()) << explain.error().message;
        while (*explain->step())
            plan += explain->column_text(3) + "\n";
    }
    EXPECT_NE(plan.find("meshes_by_leaf"), std::string::npos) << plan;
}

TEST_P(Schema, MigratesVersionOneCatalogKeepingItsRows) {
    {
        Database db = open_database();
        ASSERT_TRUE(migrate(db, 1).ok());
        ASSERT_EQ(*schema_version(db), 1);
        EXPECT_FALSE(has_column(db, "meshes", "draco_encode_seconds"));
        ASSERT_TRUE(db.execute(R"sql(
INSERT INTO meshes (name, source_path, source_size, source_mtime_ns, content_hash, input_format,
                    vertices, faces, degree_histogram, encoder_options, status, error,
                    stream_location, stream_bytes, draco_bytes, updated_at)
VALUES ('statues/lion', '/a/statues/lion.obj', 100, 5, '00000000000000ff', 'obj', 8, 6, '4:6',
        'bits=12', 'archived', '', '0000000000000000000000000000000a.pmc', 40, 50, 1);
INSERT INTO lods VALUES (1, 0, 30, 4, 4), (1, 1, 40, 8, 6);
)sql")
                        .ok());
    }
    // Opening through the catalog migrates.
    auto catalog = Catalog::open(catalog_location());
    ASSERT_TRUE(catalog.ok()) << catalog.error().message;
    EXPECT_EQ(*schema_version(catalog->database()), k_schema_version);
    auto entry = catalog->get("statues/lion");
    ASSERT_TRUE(entry.ok()) << entry.error().message;
    ASSERT_TRUE(entry->has_value());
    const CatalogEntry& lion = **entry;
    EXPECT_EQ(lion.stamp.content_hash, 0xffu);
    EXPECT_EQ(lion.draco_bytes, 50u);
    EXPECT_FALSE(lion.draco_encode_seconds.has_value());
    EXPECT_EQ(lion.stream->source_bytes, 100u);  // from the stamp: v1 did not record it
    ASSERT_EQ(lion.lods.size(), 2u);
    EXPECT_EQ(lion.lods[1], (LodRow{1, 40, 8, 6, std::nullopt}));  // no distortion before v3
    EXPECT_TRUE(lion.not_kept.empty());                            // not recorded before v4
    EXPECT_TRUE(has_column(catalog->database(), "meshes", "not_kept"));
    EXPECT_TRUE(has_relation(catalog->database(), "meshes_by_stream"));
    EXPECT_TRUE(has_relation(catalog->database(), "claims"));
    // New rows get ids after the migrated one.
    CatalogEntry next = lion;
    next.name = "statues/cat";
    ASSERT_TRUE(catalog->upsert(next).ok());
    EXPECT_GT(catalog->get("statues/cat")->value().id, lion.id);
}

TEST_P(Schema, RefusesACatalogFromANewerPmc) {
    {
        Database db = open_database();
        ASSERT_TRUE(migrate(db).ok());
        ASSERT_TRUE(force_schema_version(db, k_schema_version + 1).ok());
    }
    for (const CatalogAccess access : {CatalogAccess::create, CatalogAccess::read}) {
        auto catalog = Catalog::open(catalog_location(), {access});
        ASSERT_FALSE(catalog.ok());
        EXPECT_EQ(catalog.error().code, ErrorCode::unsupported_version);
        EXPECT_NE(catalog.error().message.find("newer"), std::string::npos);
    }
}

TEST_P(Schema, AReaderDoesNotMigrateAnOlderCatalog) {
    {
        Database db = open_database();
        ASSERT_TRUE(migrate(db, 4).ok());
    }
    auto reader = Catalog::open(catalog_location(), {CatalogAccess::read});
    ASSERT_FALSE(reader.ok());
    EXPECT_EQ(reader.error().code, ErrorCode::unsupported_version);
    Database db = open_database();
    EXPECT_EQ(*schema_version(db), 4);
}

TEST_P(Schema, ReadAccessNeverWrites) {
    ASSERT_TRUE(Catalog::open(catalog_location()).ok());
    auto reader = Catalog::open(catalog_location(), {CatalogAccess::read});
    ASSERT_TRUE(reader.ok()) << reader.error().message;
    const Status wrote = reader->database().execute(
        "INSERT INTO meta (key, value) VALUES ('written_by', 'a reader')");
    EXPECT_FALSE(wrote.ok());
    EXPECT_FALSE(reader->record_store("/elsewhere").ok());
    EXPECT_FALSE(reader->recorded_store()->has_value());
}

// Several writers creating the same new catalog at once: one migrates, under the write lock,
// and the others find it done (without the lock they would race to CREATE TABLE).
TEST_P(Schema, WritersOpeningANewCatalogAtOnceAllSucceed) {
    constexpr int k_writers = 4;
    std::vector<Status> opened(k_writers);
    std::vector<std::thread> threads;
    for (int i = 0; i < k_writers; ++i) {
        threads.emplace_back([&, i] {
            auto catalog = Catalog::open(catalog_location());
            opened[static_cast<std::size_t>(i)] = catalog.ok() ? Status{} : Status(catalog.error());
        });
    }
    for (std::thread& thread : threads)
        thread.join();
    for (const Status& status : opened)
        EXPECT_TRUE(status.ok()) << status.error().message;
    Database db = open_database();
    EXPECT_EQ(*schema_version(db), k_schema_version);
}

TEST_P(Schema, RejectsTargetsOutsideTheKnownVersions) {
    Database db = open_database();
    EXPECT_EQ(migrate(db, 0).error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(migrate(db, k_schema_version + 1).error().code, ErrorCode::invalid_argument);
}

// SQLite only: a missing file must stay missing (PostgreSQL's counterpart, a database without
// the tables, is ArchivePaths.AReaderBeforeAnyWriterFindsNoCatalog).
TEST_F(SqliteSchema, ExistingModeDoesNotCreateTheFile) {
    auto catalog = Catalog::open(temp_path() / "missing.sqlite", {CatalogAccess::read});
    ASSERT_FALSE(catalog.ok());
    EXPECT_EQ(catalog.error().code, ErrorCode::not_found);
    EXPECT_FALSE(std::filesystem::exists(temp_path() / "missing.sqlite"));
}

TEST_P(Schema, ForeignKeysCascadeLodRows) {
    Database db = open_database();
    ASSERT_TRUE(migrate(db).ok());
    // A LOD row for a mesh that does not exist is refused.
    EXPECT_FALSE(db.execute("INSERT INTO lods VALUES (42, 0, 10, 1, 1)").ok());
}

}  // namespace
}  // namespace pmc::storage

#include "pmc/storage/schema.hpp"

#include <gtest/gtest.h>

#include "pmc/storage/catalog.hpp"
#include "pmc/storage/database.hpp"
#include "pmc/storage/statement.hpp"
#include "temp_dir.hpp"

namespace pmc::storage {
namespace {

class Schema : public pmc::test::TempDirTest {
  protected:
    Database open_database() {
        auto db = Database::open(temp_path() / "catalog.sqlite");
        EXPECT_TRUE(db.ok()) << db.error().message;
        return std::move(db).value();
    }
};

bool has_column(Database& db, const std::string& table, const std::string& column) {
    auto count = db.query_int("SELECT count(*) FROM pragma_table_info('" + table +
                              "') WHERE name = '" + column + "'");
    return count.ok() && *count == 1;
}

TEST_F(Schema, OpenSetsWalForeignKeysAndBusyTimeout) {
    Database db = open_database();
    auto mode = db.prepare("PRAGMA journal_mode");
    ASSERT_TRUE(mode.ok());
    ASSERT_TRUE(mode->step().ok());
    EXPECT_EQ(mode->column_text(0), "wal");
    EXPECT_EQ(*db.query_int("PRAGMA foreign_keys"), 1);
    EXPECT_EQ(*db.query_int("PRAGMA busy_timeout"), 5000);
}

TEST_F(Schema, FreshDatabaseIsCreatedAtTheCurrentVersion) {
    Database db = open_database();
    EXPECT_EQ(*schema_version(db), 0);
    ASSERT_TRUE(migrate(db).ok());
    EXPECT_EQ(*schema_version(db), k_schema_version);
    EXPECT_TRUE(has_column(db, "meshes", "draco_decode_seconds"));
    EXPECT_TRUE(has_column(db, "lods", "byte_end"));
    EXPECT_EQ(*db.query_int("SELECT count(*) FROM sqlite_schema WHERE name = 'meta'"), 1);
    // Idempotent.
    ASSERT_TRUE(migrate(db).ok());
    EXPECT_EQ(*schema_version(db), k_schema_version);
}

TEST_F(Schema, MigratesVersionOneCatalogKeepingItsRows) {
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
    auto catalog = Catalog::open(temp_path() / "catalog.sqlite");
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
    EXPECT_EQ(*catalog->database().query_int(
                  "SELECT count(*) FROM sqlite_schema WHERE name = 'meshes_by_stream'"),
              1);
}

TEST_F(Schema, RefusesACatalogFromANewerPmc) {
    {
        Database db = open_database();
        ASSERT_TRUE(migrate(db).ok());
        ASSERT_TRUE(
            db.execute("PRAGMA user_version = " + std::to_string(k_schema_version + 1)).ok());
    }
    auto catalog = Catalog::open(temp_path() / "catalog.sqlite");
    ASSERT_FALSE(catalog.ok());
    EXPECT_EQ(catalog.error().code, ErrorCode::unsupported_version);
    EXPECT_NE(catalog.error().message.find("newer"), std::string::npos);
}

TEST_F(Schema, RejectsTargetsOutsideTheKnownVersions) {
    Database db = open_database();
    EXPECT_EQ(migrate(db, 0).error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(migrate(db, k_schema_version + 1).error().code, ErrorCode::invalid_argument);
}

TEST_F(Schema, ExistingModeDoesNotCreateTheFile) {
    auto catalog = Catalog::open(temp_path() / "missing.sqlite", {CatalogAccess::read});
    ASSERT_FALSE(catalog.ok());
    EXPECT_EQ(catalog.error().code, ErrorCode::not_found);
    EXPECT_FALSE(std::filesystem::exists(temp_path() / "missing.sqlite"));
}

TEST_F(Schema, ForeignKeysCascadeLodRows) {
    Database db = open_database();
    ASSERT_TRUE(migrate(db).ok());
    // A LOD row for a mesh that does not exist is refused.
    EXPECT_FALSE(db.execute("INSERT INTO lods VALUES (42, 0, 10, 1, 1)").ok());
}

}  // namespace
}  // namespace pmc::storage

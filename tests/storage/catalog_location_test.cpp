#include "pmc/storage/catalog_location.hpp"

#include <gtest/gtest.h>

#include "pmc/storage/catalog.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

TEST(CatalogLocation, UrisArePostgresAndEverythingElseIsAPath) {
    EXPECT_TRUE(CatalogLocation("postgresql://pmc@db.example/pmc").is_postgres());
    EXPECT_TRUE(CatalogLocation("postgres://pmc@/pmc?host=/run/pg").is_postgres());
    EXPECT_FALSE(CatalogLocation("/var/lib/pmc/catalog.sqlite").is_postgres());
    EXPECT_FALSE(CatalogLocation("postgresql:relative").is_postgres());
    EXPECT_FALSE(CatalogLocation("./postgresql://x").is_postgres());
    EXPECT_FALSE(
        CatalogLocation("POSTGRESQL://x").is_postgres());  // libpq's schemes are lower case
    EXPECT_TRUE(CatalogLocation().empty());
}

TEST(CatalogLocation, AUriIsKeptExactlyAsGiven) {
    const std::string uri = "postgresql://pmc@/pmc?host=/tmp//sock&application_name=a%20b";
    EXPECT_EQ(CatalogLocation(uri).uri(), uri);
    EXPECT_EQ(CatalogLocation(std::filesystem::path(uri)).uri(), uri);
    EXPECT_EQ(CatalogLocation(uri).display(), uri);  // nothing to redact
    EXPECT_EQ(CatalogLocation("relative/c.sqlite").sqlite_path(),
              std::filesystem::path("relative/c.sqlite"));
}

TEST(CatalogLocation, DisplayRedactsEveryPassword) {
    EXPECT_EQ(redact_password("postgresql://pmc:s3cret@db.example:5432/pmc"),
              "postgresql://pmc:***@db.example:5432/pmc");
    EXPECT_EQ(redact_password("postgresql://pmc@db/pmc?sslmode=require&password=s3cret&x=1"),
              "postgresql://pmc@db/pmc?sslmode=require&password=***&x=1");
    EXPECT_EQ(redact_password("postgres://u:p%40ss@h/d?password=a"),
              "postgres://u:***@h/d?password=***");
    EXPECT_EQ(redact_password("postgresql://u@h/d"), "postgresql://u@h/d");
    EXPECT_EQ(redact_password("postgresql:///d?host=/tmp/a:b@c"),
              "postgresql:///d?host=/tmp/a:b@c");
    EXPECT_EQ(CatalogLocation("postgresql://pmc:s3cret@h/d").display(), "postgresql://pmc:***@h/d");
}

// No server needed: nothing listens on a socket in a directory that does not exist.
TEST(CatalogLocation, AServerThatCannotBeReachedIsAnIoErrorNamingItButNotThePassword) {
    const std::string uri =
        "postgresql://pmc:s3cret@/pmc_catalog?host=/nonexistent/pmc-test-socket-dir";
    for (const CatalogAccess access : {CatalogAccess::create, CatalogAccess::read}) {
        auto catalog = Catalog::open(uri, {access});
        ASSERT_FALSE(catalog.ok());
        EXPECT_EQ(catalog.error().code, ErrorCode::io_error);
        const std::string& message = catalog.error().message;
        EXPECT_NE(message.find("postgresql://pmc:***@/pmc_catalog?host=/nonexistent/"),
                  std::string::npos)
            << message;
        EXPECT_NE(message.find("cannot connect"), std::string::npos) << message;
        EXPECT_EQ(message.find("s3cret"), std::string::npos) << message;
    }
}

TEST(CatalogLocation, TestUrisGetTheirOwnDatabase) {
    EXPECT_EQ(test::with_database("postgresql://pmc@/postgres?host=/tmp/pg", "pmc_t_1"),
              "postgresql://pmc@/pmc_t_1?host=/tmp/pg");
    EXPECT_EQ(test::with_database("postgresql://pmc@localhost:5432", "t"),
              "postgresql://pmc@localhost:5432/t");
    EXPECT_EQ(test::with_database("postgresql://h/db", "t"), "postgresql://h/t");
}

}  // namespace
}  // namespace pmc::storage

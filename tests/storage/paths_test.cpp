#include "pmc/storage/paths.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>

#include "temp_dir.hpp"
#include "test_catalogs.hpp"

namespace pmc::storage {
namespace {

// Sets environment variables for one test and restores them after.
class ScopedEnvironment {
  public:
    void set(const char* name, const std::string& value) {
        remember(name);
        ::setenv(name, value.c_str(), 1);
    }
    void unset(const char* name) {
        remember(name);
        ::unsetenv(name);
    }
    ~ScopedEnvironment() {
        for (const auto& [name, value] : m_saved) {
            if (value) {
                ::setenv(name.c_str(), value->c_str(), 1);
            } else {
                ::unsetenv(name.c_str());
            }
        }
    }

  private:
    void remember(const char* name) {
        if (m_saved.contains(name)) {
            return;
        }
        const char* value = std::getenv(name);
        m_saved[name] = value != nullptr ? std::optional<std::string>(value) : std::nullopt;
    }
    std::map<std::string, std::optional<std::string>> m_saved;
};

class Paths : public pmc::test::TempDirTest {
  protected:
    void SetUp() override {
        m_env.unset("PMC_DB");
        m_env.unset("PMC_STORE");
        m_env.set("XDG_DATA_HOME", (temp_path() / "xdg").string());
    }
    ScopedEnvironment m_env;
};

TEST_F(Paths, DefaultsFollowXdgThenHome) {
    EXPECT_EQ(*default_data_dir(), temp_path() / "xdg" / "pmc");
    EXPECT_EQ(*resolve_db_path(), temp_path() / "xdg" / "pmc" / "catalog.sqlite");
    m_env.set("XDG_DATA_HOME", "relative/ignored");
    m_env.set("HOME", "/home/someone");
    EXPECT_EQ(*default_data_dir(), std::filesystem::path("/home/someone/.local/share/pmc"));
    m_env.unset("XDG_DATA_HOME");
    m_env.unset("HOME");
    EXPECT_FALSE(default_data_dir().ok());
}

TEST_F(Paths, FlagBeatsEnvironmentBeatsDefault) {
    m_env.set("PMC_DB", "/env/catalog.sqlite");
    m_env.set("PMC_STORE", "/env/streams");
    EXPECT_EQ(*resolve_db_path(), std::filesystem::path("/env/catalog.sqlite"));
    EXPECT_EQ(*resolve_db_path("/flag/c.sqlite"), std::filesystem::path("/flag/c.sqlite"));
    EXPECT_EQ(*explicit_store_dir(), std::filesystem::path("/env/streams"));
    EXPECT_EQ(*explicit_store_dir("/flag/s"), std::filesystem::path("/flag/s"));
    m_env.unset("PMC_STORE");
    EXPECT_FALSE(explicit_store_dir().has_value());
}

TEST_F(Paths, DefaultArchiveLivesInTheDataDirectory) {
    auto archive = open_archive({}, ArchiveAccess::write);
    ASSERT_TRUE(archive.ok()) << archive.error().message;
    EXPECT_TRUE(std::filesystem::exists(temp_path() / "xdg" / "pmc" / "catalog.sqlite"));
    EXPECT_EQ(archive->store.directory(), temp_path() / "xdg" / "pmc" / "streams");
    EXPECT_EQ(**archive->catalog.recorded_store(), archive->store.directory());
}

TEST_F(Paths, APostgresUriPassesThroughUntouched) {
    const std::string uri = "postgresql://pmc@/pmc_db?host=/tmp//pmc-pg&connect_timeout=3";
    m_env.set("PMC_DB", uri);
    const Result<CatalogLocation> from_environment = resolve_db_path();
    ASSERT_TRUE(from_environment.ok());
    EXPECT_TRUE(from_environment->is_postgres());
    EXPECT_EQ(from_environment->uri(), uri);
    // A flag parsed into a path (pmcd's) is still the URI, not a path to normalize.
    const Result<CatalogLocation> from_flag = resolve_db_path(std::filesystem::path(uri));
    ASSERT_TRUE(from_flag.ok());
    EXPECT_EQ(from_flag->uri(), uri);
    EXPECT_FALSE(resolve_db_path("relative/postgresql://x")->is_postgres());
}

// Paths of both backends: the archive opened through open_archive().
class ArchivePaths : public test::CatalogBackendTest {
  protected:
    void SetUp() override {
        CatalogBackendTest::SetUp();
        m_env.unset("PMC_DB");
        m_env.unset("PMC_STORE");
        m_env.set("XDG_DATA_HOME", (temp_path() / "xdg").string());
    }
    ScopedEnvironment m_env;
};

INSTANTIATE_TEST_SUITE_P(Backends, ArchivePaths, PMC_CATALOG_BACKENDS);

TEST_P(ArchivePaths, ReadersFindTheStoreTheCatalogRecorded) {
    const ArchiveLocation written{catalog_location(), temp_path() / "s"};
    ASSERT_TRUE(open_archive(written, ArchiveAccess::write).ok());
    auto reader = open_archive({catalog_location(), {}}, ArchiveAccess::read);
    ASSERT_TRUE(reader.ok()) << reader.error().message;
    EXPECT_EQ(reader->store.directory(), temp_path() / "s");
}

TEST_P(ArchivePaths, AReaderBeforeAnyWriterFindsNoCatalog) {
    auto reader = open_archive({catalog_location(), {}}, ArchiveAccess::read);
    ASSERT_FALSE(reader.ok());
    EXPECT_EQ(reader.error().code, ErrorCode::not_found);
    EXPECT_NE(reader.error().message.find("no catalog at"), std::string::npos)
        << reader.error().message;
}

// SQLite keeps the streams beside the catalog file by default; a server has no "beside".
TEST_P(ArchivePaths, TheFirstWriterOfAPostgresCatalogNeedsAStore) {
    auto archive = open_archive({catalog_location(), {}}, ArchiveAccess::write);
    if (!is_postgres()) {
        ASSERT_TRUE(archive.ok()) << archive.error().message;
        EXPECT_EQ(archive->store.directory(), temp_path() / "streams");
        return;
    }
    ASSERT_FALSE(archive.ok());
    EXPECT_EQ(archive.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(archive.error().message.find("--store"), std::string::npos)
        << archive.error().message;
}

TEST_P(ArchivePaths, WriterWithAnotherStoreIsRefused) {
    const CatalogLocation db = catalog_location();
    ASSERT_TRUE(open_archive({db, temp_path() / "s1"}, ArchiveAccess::write).ok());
    auto other = open_archive({db, temp_path() / "s2"}, ArchiveAccess::write);
    ASSERT_FALSE(other.ok());
    EXPECT_EQ(other.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(other.error().message.find("s1"), std::string::npos);
    EXPECT_TRUE(open_archive({db, {}}, ArchiveAccess::write).ok());
}

TEST_F(Paths, ReaderNeedsAnExistingCatalog) {
    auto missing = open_archive({temp_path() / "none.sqlite", {}}, ArchiveAccess::read);
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().code, ErrorCode::not_found);
}

}  // namespace
}  // namespace pmc::storage

#pragma once
// Fresh catalogs for the storage tests, on either backend, so that every test of catalog
// behaviour runs on both (value-parameterized: INSTANTIATE_TEST_SUITE_P(Backends, Suite,
// PMC_CATALOG_BACKENDS)).
//   SQLite:     a file in the test's temporary directory.
//   PostgreSQL: a new database (pmc_t_<pid>_<n>) on the server $PMC_TEST_POSTGRES names, a base
//               URI such as postgresql://pmc@/postgres?host=/tmp/pmc-pg (deploy/test-postgres.sh
//               starts one and prints it). It is created through the base URI's database and
//               dropped when the test ends, so tests run in parallel under ctest.
// Without $PMC_TEST_POSTGRES the PostgreSQL instances skip, saying why.

#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "pmc/storage/catalog_location.hpp"
#include "temp_dir.hpp"

namespace pmc::storage::test {

enum class Backend { sqlite, postgres };

// "sqlite", "postgres": the instances' names, and how gtest prints a parameter.
std::string backend_name(const ::testing::TestParamInfo<Backend>& info);
void PrintTo(Backend backend, std::ostream* out);

#define PMC_CATALOG_BACKENDS                                    \
    ::testing::Values(::pmc::storage::test::Backend::sqlite,    \
                      ::pmc::storage::test::Backend::postgres), \
        ::pmc::storage::test::backend_name

// `base_uri` with its database (the URI's path) replaced by `database`; the query is kept.
std::string with_database(std::string_view base_uri, std::string_view database);

// `text` in single quotes for sh -c (a URI holds '?' and '&').
std::string shell_quoted(std::string_view text);

// A PostgreSQL database made for one test and dropped (WITH (FORCE)) by the destructor.
class ScratchDatabase {
  public:
    // Throws std::runtime_error, with the server's message, when it cannot be created.
    explicit ScratchDatabase(const std::string& base_uri);
    ~ScratchDatabase();
    ScratchDatabase(const ScratchDatabase&) = delete;
    ScratchDatabase& operator=(const ScratchDatabase&) = delete;

    const std::string& uri() const { return m_uri; }

  private:
    std::string m_base_uri, m_name, m_uri;
};

class CatalogBackendTest : public pmc::test::TempDirTest,
                           public ::testing::WithParamInterface<Backend> {
  protected:
    // Skips a PostgreSQL instance without $PMC_TEST_POSTGRES. A derived SetUp() calls this
    // first and returns when IsSkipped().
    void SetUp() override;

    Backend backend() const { return GetParam(); }
    bool is_postgres() const { return GetParam() == Backend::postgres; }

    // This test's catalog: empty until something opens it to write. The same on every call.
    const CatalogLocation& catalog_location() const { return m_location; }
    // Another fresh, empty catalog (SQLite: temp_path() / sqlite_name).
    CatalogLocation another_catalog(const std::string& sqlite_name);

  private:
    // Destroyed after the derived fixture's members (catalogs still connected to them).
    std::vector<std::unique_ptr<ScratchDatabase>> m_databases;
    CatalogLocation m_location;
};

}  // namespace pmc::storage::test

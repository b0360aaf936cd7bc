#include "test_catalogs.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <stdexcept>

#include "pmc/storage/database.hpp"

namespace pmc::storage::test {

namespace {

const char* postgres_base_uri() {
    const char* uri = std::getenv("PMC_TEST_POSTGRES");
    return uri != nullptr && *uri != '\0' ? uri : nullptr;
}

Database maintenance_connection(const std::string& base_uri) {
    auto db = Database::open(CatalogLocation(base_uri));
    if (!db.ok())
        throw std::runtime_error("PMC_TEST_POSTGRES: " + db.error().message);
    return std::move(db).value();
}

}  // namespace

std::string backend_name(const ::testing::TestParamInfo<Backend>& info) {
    return info.param == Backend::sqlite ? "sqlite" : "postgres";
}

void PrintTo(Backend backend, std::ostream* out) {
    *out << (backend == Backend::sqlite ? "sqlite" : "postgres");
}

std::string with_database(std::string_view base_uri, std::string_view database) {
    const std::size_t authority = base_uri.find("://");
    const std::size_t start = authority == std::string_view::npos ? 0 : authority + 3;
    const std::size_t query = std::min(base_uri.find('?', start), base_uri.size());
    const std::size_t slash = std::min(base_uri.find('/', start), query);
    return std::string(base_uri.substr(0, slash)) + "/" + std::string(database) +
           std::string(base_uri.substr(query));
}

std::string shell_quoted(std::string_view text) {
    std::string quoted = "'";
    for (const char c : text)
        quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

ScratchDatabase::ScratchDatabase(const std::string& base_uri) : m_base_uri(base_uri) {
    static std::atomic<int> counter{0};
    m_name = "pmc_t_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    m_uri = with_database(base_uri, m_name);
    Database maintenance = maintenance_connection(base_uri);
    const Status created = maintenance.execute("CREATE DATABASE " + m_name);
    if (!created.ok())
        throw std::runtime_error("cannot create test database: " + created.error().message);
}

ScratchDatabase::~ScratchDatabase() {
    try {
        Database maintenance = maintenance_connection(m_base_uri);
        const Status dropped =
            maintenance.execute("DROP DATABASE IF EXISTS " + m_name + " WITH (FORCE)");
        if (!dropped.ok())
            ADD_FAILURE() << "cannot drop test database: " << dropped.error().message;
    } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
    }
}

void CatalogBackendTest::SetUp() {
    if (is_postgres() && postgres_base_uri() == nullptr) {
        GTEST_SKIP() << "PMC_TEST_POSTGRES is not set (a base URI such as "
                        "postgresql://pmc@/postgres?host=DIR; deploy/test-postgres.sh start DIR "
                        "prints one)";
    }
    m_location = another_catalog("catalog.sqlite");
}

CatalogLocation CatalogBackendTest::another_catalog(const std::string& sqlite_name) {
    if (!is_postgres())
        return CatalogLocation(temp_path() / sqlite_name);
    m_databases.push_back(std::make_unique<ScratchDatabase>(postgres_base_uri()));
    return CatalogLocation(m_databases.back()->uri());
}

}  // namespace pmc::storage::test

#include "pmc/storage/database.hpp"

#include <sqlite3.h>

#include <string>
#include <system_error>
#include <utility>

#include "pmc/storage/statement.hpp"

namespace pmc::storage {

namespace {

Error sqlite_error(sqlite3* db, int rc, std::string_view context,
                   const std::filesystem::path& path) {
    const char* detail = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    std::string message = path.string() + ": " + std::string(context) + ": " + detail;
    const int primary = rc & 0xff;
    const ErrorCode code = primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB
                               ? ErrorCode::corrupt_stream
                               : ErrorCode::io_error;
    return make_error(code, std::move(message));
}

}  // namespace

Result<Database> Database::open(const std::filesystem::path& path, const DatabaseOptions& options) {
    std::error_code ec;
    if (options.mode == OpenMode::existing && !std::filesystem::exists(path, ec)) {
        return make_error(ErrorCode::not_found, path.string() + ": no such database file");
    }
    int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX;
    if (options.mode == OpenMode::create) {
        flags |= SQLITE_OPEN_CREATE;
    }
    sqlite3* handle = nullptr;
    const int rc = sqlite3_open_v2(path.c_str(), &handle, flags, nullptr);
    // From here the Database owns the handle (sqlite3_open_v2 allocates one even on failure).
    Database db(handle, path);
    if (rc != SQLITE_OK) {
        return sqlite_error(handle, rc, "cannot open", path);
    }
    sqlite3_extended_result_codes(handle, 1);
    sqlite3_busy_timeout(handle, options.busy_timeout_ms);
    // journal_mode=WAL is persistent: setting it again on a WAL database is a no-op that takes
    // no write lock, so readers can open while a writer works.
    PMC_TRY(db.execute("PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL;"));
    auto mode = db.prepare("PRAGMA journal_mode = WAL");
    if (!mode) {
        return mode.error();
    }
    PMC_TRY_ASSIGN(const bool has_row, mode->step());
    if (!has_row || mode->column_text(0) != "wal") {
        return make_error(ErrorCode::io_error, path.string() + ": cannot switch to WAL mode");
    }
    return db;
}

Database::Database(Database&& other) noexcept
    : m_db(std::exchange(other.m_db, nullptr)), m_path(std::move(other.m_path)) {}

Database& Database::operator=(Database&& other) noexcept {
    if (this != &other) {
        sqlite3_close_v2(m_db);
        m_db = std::exchange(other.m_db, nullptr);
        m_path = std::move(other.m_path);
    }
    return *this;
}

Database::~Database() {
    sqlite3_close_v2(m_db);
}

Status Database::execute(std::string_view sql) {
    const std::string text(sql);
    char* message = nullptr;
    const int rc = sqlite3_exec(m_db, text.c_str(), nullptr, nullptr, &message);
    if (rc != SQLITE_OK) {
        std::string detail = message != nullptr ? message : sqlite3_errstr(rc);
        sqlite3_free(message);
        return sqlite_error(nullptr, rc, detail, m_path);
    }
    return {};
}

Result<Statement> Database::prepare(std::string_view sql) {
    sqlite3_stmt* statement = nullptr;
    const int rc =
        sqlite3_prepare_v2(m_db, sql.data(), static_cast<int>(sql.size()), &statement, nullptr);
    if (rc != SQLITE_OK) {
        return last_error("cannot prepare \"" + std::string(sql.substr(0, 60)) + "\"");
    }
    return Statement(*this, statement);
}

Result<std::int64_t> Database::query_int(std::string_view sql) {
    PMC_TRY_ASSIGN(Statement statement, prepare(sql));
    PMC_TRY_ASSIGN(const bool has_row, statement.step());
    if (!has_row) {
        return make_error(ErrorCode::internal,
                          m_path.string() + ": no row from \"" + std::string(sql) + "\"");
    }
    return statement.column_int(0);
}

std::int64_t Database::last_insert_rowid() const {
    return sqlite3_last_insert_rowid(m_db);
}

bool Database::in_transaction() const {
    return sqlite3_get_autocommit(m_db) == 0;
}

Error Database::last_error(std::string_view context) const {
    return sqlite_error(m_db, sqlite3_extended_errcode(m_db), context, m_path);
}

}  // namespace pmc::storage

// The SQLite backend: one catalog file (database.hpp says how writers and readers open it).
#include <sqlite3.h>
#include <sys/statvfs.h>

#include <cassert>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

#include "backend.hpp"
#include "pmc/storage/transaction.hpp"

namespace pmc::storage::detail {

namespace {

// SQLite words a full disk in several ways ("database or disk is full", or a "disk I/O error"
// from a write or a shared-memory resize that failed with ENOSPC): the errno of the system call
// that failed is what says so, and the message says it first.
Error sqlite_error(sqlite3* db, int rc, std::string_view context, const std::filesystem::path& path,
                   std::string_view detail = {}) {
    const std::string reason = !detail.empty()
                                   ? std::string(detail)
                                   : (db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
    const int primary = rc & 0xff;
    // The connection's errno is that of its last failed system call: it speaks for this error
    // only when this error is one of the system's.
    const bool system_failure =
        primary == SQLITE_IOERR || primary == SQLITE_FULL || primary == SQLITE_CANTOPEN;
    const int system_errno = db != nullptr && system_failure ? sqlite3_system_errno(db) : 0;
    std::string message = path.string() + ": " + std::string(context) + ": ";
    ErrorCode code = ErrorCode::io_error;
    if (primary == SQLITE_FULL || system_errno == ENOSPC || system_errno == EDQUOT) {
        code = ErrorCode::no_space;
        message += std::strerror(system_errno == EDQUOT ? EDQUOT : ENOSPC);
        message += " (SQLite: " + reason + ")";
        return make_error(code, std::move(message));
    }
    if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB)
        code = ErrorCode::corrupt_stream;
    return make_error(code, message + reason);
}

// "file:" URI of a path, every byte outside [A-Za-z0-9/._-] percent-encoded.
std::string file_uri(const std::filesystem::path& path, std::string_view query) {
    static constexpr char k_hex[] = "0123456789ABCDEF";
    std::string uri = "file:";
    for (const char c : std::filesystem::absolute(path).string()) {
        const auto byte = static_cast<unsigned char>(c);
        if (std::isalnum(byte) || c == '/' || c == '.' || c == '_' || c == '-') {
            uri += c;
        } else {
            uri += '%';
            uri += k_hex[byte >> 4];
            uri += k_hex[byte & 0xf];
        }
    }
    return uri + "?" + std::string(query);
}

bool on_read_only_file_system(const std::filesystem::path& path) {
    struct statvfs info {};
    return ::statvfs(path.c_str(), &info) == 0 && (info.f_flag & ST_RDONLY) != 0;
}

class SqliteStatement final : public StatementBackend {
  public:
    SqliteStatement(sqlite3_stmt* statement, const std::filesystem::path& path)
        : m_stmt(statement), m_path(path) {}
    SqliteStatement(const SqliteStatement&) = delete;
    SqliteStatement& operator=(const SqliteStatement&) = delete;
    ~SqliteStatement() override { sqlite3_finalize(m_stmt); }

    void bind_int(int index, std::int64_t value) override {
        note_bind(sqlite3_bind_int64(m_stmt, index, value), index);
    }
    void bind_double(int index, double value) override {
        note_bind(sqlite3_bind_double(m_stmt, index, value), index);
    }
    void bind_text(int index, std::string_view value) override {
        note_bind(sqlite3_bind_text64(m_stmt, index, value.data(), value.size(), SQLITE_TRANSIENT,
                                      SQLITE_UTF8),
                  index);
    }
    void bind_null(int index) override { note_bind(sqlite3_bind_null(m_stmt, index), index); }

    Result<bool> step() override;
    void reset() override {
        sqlite3_reset(m_stmt);
        sqlite3_clear_bindings(m_stmt);
        m_bind_error = 0;
        m_bind_error_index = 0;
    }

    bool is_null(int column) const override {
        return sqlite3_column_type(m_stmt, column) == SQLITE_NULL;
    }
    std::int64_t column_int(int column) const override {
        return sqlite3_column_int64(m_stmt, column);
    }
    double column_double(int column) const override {
        return sqlite3_column_double(m_stmt, column);
    }
    std::string column_text(int column) const override {
        const auto* text = sqlite3_column_text(m_stmt, column);
        const int size = sqlite3_column_bytes(m_stmt, column);
        if (text == nullptr)
            return {};
        return std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(size));
    }

  private:
    void note_bind(int rc, int index) {
        // SQLITE_RANGE would be a wrong index in our own SQL: a bug, caught in tests.
        assert(rc != SQLITE_RANGE);
        if (rc != SQLITE_OK && m_bind_error == 0) {
            m_bind_error = rc;
            m_bind_error_index = index;
        }
    }

    sqlite3_stmt* m_stmt = nullptr;
    std::filesystem::path m_path;
    int m_bind_error = 0;  // first failed bind's result code, reported by step()
    int m_bind_error_index = 0;
};

Result<bool> SqliteStatement::step() {
    if (m_bind_error != 0) {
        return make_error(ErrorCode::internal, m_path.string() + ": cannot bind parameter " +
                                                   std::to_string(m_bind_error_index) + ": " +
                                                   sqlite3_errstr(m_bind_error));
    }
    const int rc = sqlite3_step(m_stmt);
    if (rc == SQLITE_ROW)
        return true;
    if (rc == SQLITE_DONE)
        return false;
    sqlite3* db = sqlite3_db_handle(m_stmt);
    const std::string sql = sqlite3_sql(m_stmt);
    return sqlite_error(db, sqlite3_extended_errcode(db),
                        "cannot run \"" + sql.substr(0, 60) + "\"", m_path);
}

class SqliteDatabase final : public DatabaseBackend {
  public:
    SqliteDatabase(sqlite3* db, std::filesystem::path path) : m_db(db), m_path(std::move(path)) {}
    SqliteDatabase(const SqliteDatabase&) = delete;
    SqliteDatabase& operator=(const SqliteDatabase&) = delete;
    ~SqliteDatabase() override { sqlite3_close_v2(m_db); }

    DatabaseKind kind() const override { return DatabaseKind::sqlite; }
    Status execute(std::string_view sql) override;
    Result<std::unique_ptr<StatementBackend>> prepare(std::string_view sql) override;
    bool in_transaction() const override { return sqlite3_get_autocommit(m_db) == 0; }
    Status begin(TransactionKind kind) override {
        return execute(kind == TransactionKind::write ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED");
    }
    Status commit() override { return execute("COMMIT"); }
    Error last_error(std::string_view context) const override {
        return sqlite_error(m_db, sqlite3_extended_errcode(m_db), context, m_path);
    }

    sqlite3* handle() const { return m_db; }

  private:
    sqlite3* m_db = nullptr;
    std::filesystem::path m_path;
};

Status SqliteDatabase::execute(std::string_view sql) {
    const std::string text(sql);
    char* message = nullptr;
    const int rc = sqlite3_exec(m_db, text.c_str(), nullptr, nullptr, &message);
    if (rc != SQLITE_OK) {
        std::string detail = message != nullptr ? message : sqlite3_errstr(rc);
        sqlite3_free(message);
        std::string statement = "\"";  // appended: GCC 12 misreports "\"" + string under -Wrestrict
        statement.append(text, 0, 40).append("\"");
        return sqlite_error(m_db, rc, statement, m_path, detail);
    }
    return {};
}

Result<std::unique_ptr<StatementBackend>> SqliteDatabase::prepare(std::string_view sql) {
    sqlite3_stmt* statement = nullptr;
    const int rc =
        sqlite3_prepare_v2(m_db, sql.data(), static_cast<int>(sql.size()), &statement, nullptr);
    if (rc != SQLITE_OK)
        return last_error("cannot prepare \"" + std::string(sql.substr(0, 60)) + "\"");
    return std::unique_ptr<StatementBackend>(std::make_unique<SqliteStatement>(statement, m_path));
}

Status first_read(SqliteDatabase& db) {
    auto tables = db.prepare("SELECT count(*) FROM sqlite_master");
    if (!tables)
        return tables.error();
    const Result<bool> row = (*tables)->step();
    return row.ok() ? Status{} : Status(row.error());
}

Status switch_to_wal(SqliteDatabase& db, const std::filesystem::path& path) {
    PMC_TRY_ASSIGN(const std::unique_ptr<StatementBackend> mode,
                   db.prepare("PRAGMA journal_mode = WAL"));
    PMC_TRY_ASSIGN(const bool has_row, mode->step());
    if (!has_row || mode->column_text(0) != "wal") {
        return make_error(ErrorCode::io_error, path.string() + ": cannot switch to WAL mode");
    }
    return {};
}

// A writer puts the database in WAL mode (persistent: setting it again on a WAL database is a
// no-op that takes no write lock, so readers can open while a writer works) and keeps the -wal
// and -shm files when it closes: a reader that may not create files (another user, or a
// read-only mount) can only open a WAL database whose -wal and -shm are there.
// The switch of a new file takes an exclusive lock without calling the busy handler, so
// writers creating one catalog at once retry it themselves, up to the busy timeout.
Status prepare_writer(SqliteDatabase& db, const std::filesystem::path& path, int busy_timeout_ms) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(busy_timeout_ms);
    while (true) {
        Status switched = switch_to_wal(db, path);
        if (switched.ok())
            break;
        const bool busy = (sqlite3_errcode(db.handle()) & 0xff) == SQLITE_BUSY;
        if (!busy || std::chrono::steady_clock::now() >= deadline)
            return switched;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    int persist = 1;
    sqlite3_file_control(db.handle(), "main", SQLITE_FCNTL_PERSIST_WAL, &persist);
    return {};
}

// sqlite3_open_v2(name, flags) plus the settings every connection gets.
Result<std::unique_ptr<SqliteDatabase>> connect(const std::string& name, int flags,
                                                const std::filesystem::path& path,
                                                int busy_timeout_ms) {
    sqlite3* handle = nullptr;
    const int rc = sqlite3_open_v2(name.c_str(), &handle, flags | SQLITE_OPEN_NOMUTEX, nullptr);
    // From here the backend owns the handle (sqlite3_open_v2 allocates one even on failure).
    auto db = std::make_unique<SqliteDatabase>(handle, path);
    if (rc != SQLITE_OK)
        return sqlite_error(handle, rc, "cannot open", path);
    sqlite3_extended_result_codes(handle, 1);
    sqlite3_busy_timeout(handle, busy_timeout_ms);
    PMC_TRY(db->execute("PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL;"));
    return db;
}

}  // namespace

Result<std::unique_ptr<DatabaseBackend>> open_sqlite(const std::filesystem::path& path,
                                                     const DatabaseOptions& options) {
    std::error_code ec;
    if (options.mode != OpenMode::create && !std::filesystem::exists(path, ec)) {
        // A directory on the way this user may not enter is not a missing catalog.
        if (ec && ec != std::errc::no_such_file_or_directory)
            return make_error(ErrorCode::io_error, path.string() + ": " + ec.message());
        return make_error(ErrorCode::not_found, path.string() + ": no such database file");
    }
    if (options.mode != OpenMode::read_only) {
        const int flags =
            SQLITE_OPEN_READWRITE | (options.mode == OpenMode::create ? SQLITE_OPEN_CREATE : 0);
        PMC_TRY_ASSIGN(std::unique_ptr<SqliteDatabase> db,
                       connect(path.string(), flags, path, options.busy_timeout_ms));
        PMC_TRY(prepare_writer(*db, path, options.busy_timeout_ms));
        return std::unique_ptr<DatabaseBackend>(std::move(db));
    }
    const int flags = SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
    // The first read opens the WAL index: that is where a reader that may not create the -shm
    // file fails (in the connection's first pragma, or in the probe).
    Result<std::unique_ptr<SqliteDatabase>> db =
        connect(file_uri(path, "mode=ro"), flags, path, options.busy_timeout_ms);
    const Status read = db.ok() ? first_read(**db) : Status(db.error());
    if (read.ok())
        return std::unique_ptr<DatabaseBackend>(std::move(*db));
    if (on_read_only_file_system(path)) {
        // Nothing can change on a read-only mount: no locks, no WAL index needed.
        PMC_TRY_ASSIGN(
            std::unique_ptr<SqliteDatabase> immutable,
            connect(file_uri(path, "immutable=1"), flags, path, options.busy_timeout_ms));
        return std::unique_ptr<DatabaseBackend>(std::move(immutable));
    }
    return read.error().with_context(
        "cannot read the catalog (a reader needs its -wal and -shm files beside it, which pmcd "
        "and pmc add leave in place; run one of them once)");
}

}  // namespace pmc::storage::detail

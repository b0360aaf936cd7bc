#include "pmc/storage/database.hpp"

#include <sqlite3.h>
#include <sys/statvfs.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>
#include <utility>

#include "pmc/storage/statement.hpp"

namespace pmc::storage {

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

Status first_read(Database& db) {
    const Result<std::int64_t> tables = db.query_int("SELECT count(*) FROM sqlite_master");
    return tables.ok() ? Status{} : Status(tables.error());
}

bool on_read_only_file_system(const std::filesystem::path& path) {
    struct statvfs info {};
    return ::statvfs(path.c_str(), &info) == 0 && (info.f_flag & ST_RDONLY) != 0;
}

// A writer puts the database in WAL mode (persistent: setting it again on a WAL database is a
// no-op that takes no write lock, so readers can open while a writer works) and keeps the -wal
// and -shm files when it closes: a reader that may not create files (another user, or a
// read-only mount) can only open a WAL database whose -wal and -shm are there.
Status prepare_writer(Database& db, const std::filesystem::path& path) {
    auto mode = db.prepare("PRAGMA journal_mode = WAL");
    if (!mode)
        return mode.error();
    PMC_TRY_ASSIGN(const bool has_row, mode->step());
    if (!has_row || mode->column_text(0) != "wal") {
        return make_error(ErrorCode::io_error, path.string() + ": cannot switch to WAL mode");
    }
    int persist = 1;
    sqlite3_file_control(db.handle(), "main", SQLITE_FCNTL_PERSIST_WAL, &persist);
    return {};
}

}  // namespace

Result<Database> Database::connect(const std::string& name, int flags,
                                   const std::filesystem::path& path, int busy_timeout_ms) {
    sqlite3* handle = nullptr;
    const int rc = sqlite3_open_v2(name.c_str(), &handle, flags | SQLITE_OPEN_NOMUTEX, nullptr);
    // From here the Database owns the handle (sqlite3_open_v2 allocates one even on failure).
    Database db(handle, path);
    if (rc != SQLITE_OK)
        return sqlite_error(handle, rc, "cannot open", path);
    sqlite3_extended_result_codes(handle, 1);
    sqlite3_busy_timeout(handle, busy_timeout_ms);
    PMC_TRY(db.execute("PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL;"));
    return db;
}

Result<Database> Database::open(const std::filesystem::path& path, const DatabaseOptions& options) {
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
        PMC_TRY_ASSIGN(Database db, connect(path.string(), flags, path, options.busy_timeout_ms));
        PMC_TRY(prepare_writer(db, path));
        return db;
    }
    const int flags = SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
    // The first read opens the WAL index: that is where a reader that may not create the -shm
    // file fails (in the connection's first pragma, or in the probe).
    Result<Database> db = connect(file_uri(path, "mode=ro"), flags, path, options.busy_timeout_ms);
    const Status read = db.ok() ? first_read(*db) : Status(db.error());
    if (read.ok())
        return db;
    if (on_read_only_file_system(path)) {
        // Nothing can change on a read-only mount: no locks, no WAL index needed.
        return connect(file_uri(path, "immutable=1"), flags, path, options.busy_timeout_ms);
    }
    return read.error().with_context(
        "cannot read the catalog (a reader needs its -wal and -shm files beside it, which pmcd "
        "and pmc add leave in place; run one of them once)");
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
        std::string statement = "\"";  // appended: GCC 12 misreports "\"" + string under -Wrestrict
        statement.append(text, 0, 40).append("\"");
        return sqlite_error(m_db, rc, statement, m_path, detail);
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

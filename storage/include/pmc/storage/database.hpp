#pragma once
// RAII over one SQLite connection, with foreign keys on and a busy timeout. Writers put the
// database in WAL mode and leave its -wal and -shm files in place when they close, so that
// readers, which never write (OpenMode::read_only), can open it without creating a file: as
// another user who may only read it, or on a read-only mount (where it is opened immutable).
// A full disk is ErrorCode::no_space, whichever way SQLite words it.
// Low-level: the catalog is the API the rest of pmc uses; these types exist so that every
// statement and transaction is closed by scope, never by hand.
// Thread-safety: one Database per thread (SQLite's own serialization is not relied upon).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"

struct sqlite3;

namespace pmc::storage {

class Statement;

enum class OpenMode {
    create,     // read-write; create the file when missing
    existing,   // read-write; not_found when the file is missing
    read_only,  // never writes; not_found when the file is missing
};

struct DatabaseOptions {
    OpenMode mode = OpenMode::create;
    int busy_timeout_ms = 5000;
};

class Database {
  public:
    // Opens the file, sets foreign_keys=ON and the busy timeout, and for writers WAL mode with
    // persistent -wal and -shm files (see above). Errors name the file.
    static Result<Database> open(const std::filesystem::path& path,
                                 const DatabaseOptions& options = {});

    Database(Database&& other) noexcept;
    Database& operator=(Database&& other) noexcept;
    Database(const Database&) = delete;
    Database& operator=(const Database&) = delete;
    ~Database();

    // Runs one or more statements that return no rows.
    Status execute(std::string_view sql);
    Result<Statement> prepare(std::string_view sql);

    // Scalar helpers for PRAGMAs and counts: the first column of the first row.
    Result<std::int64_t> query_int(std::string_view sql);

    std::int64_t last_insert_rowid() const;
    bool in_transaction() const;  // not in autocommit mode

    // The connection's last error as an Error, prefixed by `context` and the file name.
    Error last_error(std::string_view context) const;

    sqlite3* handle() const { return m_db; }
    const std::filesystem::path& path() const { return m_path; }

  private:
    Database(sqlite3* db, std::filesystem::path path) : m_db(db), m_path(std::move(path)) {}
    // sqlite3_open_v2(name, flags) plus the settings every connection gets.
    static Result<Database> connect(const std::string& name, int flags,
                                    const std::filesystem::path& path, int busy_timeout_ms);

    sqlite3* m_db = nullptr;
    std::filesystem::path m_path;
};

}  // namespace pmc::storage

#pragma once
// RAII over one catalog connection: a SQLite file or a PostgreSQL database (see
// catalog_location.hpp), behind one API. SQL is written once, with SQLite's "?" / "?N"
// placeholders; on PostgreSQL they become $N (outside string literals) and run in text format.
//
// SQLite: foreign keys on and a busy timeout. Writers put the database in WAL mode and leave
// its -wal and -shm files in place when they close, so that readers, which never write
// (OpenMode::read_only), can open it without creating a file: as another user who may only read
// it, or on a read-only mount (where it is opened immutable).
// PostgreSQL: the busy timeout is the lock timeout of write transactions (transaction.hpp); a
// read_only connection has default_transaction_read_only on, so the server refuses any write.
// A connection that fails is io_error naming the server and database (never the password).
//
// A full disk is ErrorCode::no_space on both, whichever way the backend words it.
// Low-level: the catalog is the API the rest of pmc uses; these types exist so that every
// statement and transaction is closed by scope, never by hand.
// Thread-safety: one Database per thread (neither backend's own serialization is relied upon).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"
#include "pmc/storage/catalog_location.hpp"

namespace pmc::storage {

class Statement;
enum class TransactionKind;

namespace detail {
class DatabaseBackend;
}

enum class DatabaseKind { sqlite, postgres };

enum class OpenMode {
    create,     // read-write; SQLite: create the file when missing
    existing,   // read-write; SQLite: not_found when the file is missing
    read_only,  // never writes; SQLite: not_found when the file is missing
};

struct DatabaseOptions {
    OpenMode mode = OpenMode::create;
    int busy_timeout_ms = 5000;
};

class Database {
  public:
    // SQLite: opens the file, sets foreign_keys=ON and the busy timeout, and for writers WAL
    // mode with persistent -wal and -shm files (see above). PostgreSQL: connects (see above).
    // Errors name the file or the server.
    static Result<Database> open(const CatalogLocation& location,
                                 const DatabaseOptions& options = {});

    Database(Database&& other) noexcept;
    Database& operator=(Database&& other) noexcept;
    Database(const Database&) = delete;
    Database& operator=(const Database&) = delete;
    ~Database();

    DatabaseKind kind() const;
    const CatalogLocation& location() const { return m_location; }
    std::string name() const { return m_location.display(); }  // for messages

    // Runs one or more statements that take no parameters and return no rows.
    Status execute(std::string_view sql);
    Result<Statement> prepare(std::string_view sql);

    // Scalar helper for counts (and SQLite's PRAGMAs): the first column of the first row.
    Result<std::int64_t> query_int(std::string_view sql);

    bool in_transaction() const;  // SQLite: not in autocommit mode

    // The outermost BEGIN and COMMIT of a Transaction (transaction.hpp), as each backend spells
    // them; Transaction is their one caller.
    Status begin(TransactionKind kind);
    Status commit();

    // The connection's last error as an Error, prefixed by the location and `context`.
    Error last_error(std::string_view context) const;

  private:
    Database(std::unique_ptr<detail::DatabaseBackend> backend, CatalogLocation location);

    std::unique_ptr<detail::DatabaseBackend> m_backend;
    CatalogLocation m_location;
};

}  // namespace pmc::storage

#pragma once
// RAII transaction. A transaction that is not committed is rolled back by its destructor: a
// destructor never commits. Opened inside another transaction it becomes a SAVEPOINT, so
// functions that write can open their own and still be grouped by a caller.
//
// Both backends give a kind the same meaning:
//   write  SQLite: BEGIN IMMEDIATE. PostgreSQL: BEGIN (read committed) then
//          pg_advisory_xact_lock on the catalog's one key, with the busy timeout as
//          lock_timeout. Either way one writer at a time, and a writer that got the lock sees
//          every earlier writer's commit (Archiver::commit's store cleanup relies on that).
//   read   SQLite: BEGIN DEFERRED. PostgreSQL: BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY.
//          Either way a consistent snapshot across several lookups.
// Where the backends differ: a failed statement inside a PostgreSQL transaction aborts all of
// it (commit() then fails and rolls it back), where SQLite undoes only that statement; and a
// write inside a read transaction fails on PostgreSQL (READ ONLY), where SQLite upgrades it to
// a write (and may fail with SQLITE_BUSY). Write under begin_write() only.

#include <string>

#include "pmc/codec/status.hpp"

namespace pmc::storage {

class Database;

enum class TransactionKind {
    read,   // a snapshot for reading
    write,  // takes the write lock now (waits up to the busy timeout), so a writer never fails
            // half-way with SQLITE_BUSY on the read-to-write upgrade
};

class Transaction {
  public:
    static Result<Transaction> begin(Database& db, TransactionKind kind);

    Transaction(Transaction&& other) noexcept;
    Transaction& operator=(Transaction&&) = delete;
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    ~Transaction();

    Status commit();
    Status rollback();
    bool active() const { return m_db != nullptr; }

  private:
    Transaction(Database& db, std::string savepoint)
        : m_db(&db), m_savepoint(std::move(savepoint)) {}

    Database* m_db = nullptr;
    std::string m_savepoint;  // empty for an outermost transaction
};

}  // namespace pmc::storage

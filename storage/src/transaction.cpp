#include "pmc/storage/transaction.hpp"

#include <atomic>
#include <string>
#include <utility>

#include "pmc/storage/database.hpp"

namespace pmc::storage {

namespace {

// Savepoint names only need to be unique among those open on one connection at a time.
std::string next_savepoint_name() {
    static std::atomic<unsigned> counter{0};
    return "pmc_sp_" + std::to_string(counter.fetch_add(1));
}

}  // namespace

Result<Transaction> Transaction::begin(Database& db, TransactionKind kind) {
    if (db.in_transaction()) {
        std::string savepoint = next_savepoint_name();
        PMC_TRY(db.execute("SAVEPOINT " + savepoint));
        return Transaction(db, std::move(savepoint));
    }
    PMC_TRY(db.begin(kind));
    return Transaction(db, {});
}

Transaction::Transaction(Transaction&& other) noexcept
    : m_db(std::exchange(other.m_db, nullptr)), m_savepoint(std::move(other.m_savepoint)) {}

Transaction::~Transaction() {
    if (active()) {
        // Nothing to report to in a destructor; the rollback is what leaves the old state.
        (void)rollback();
    }
}

Status Transaction::commit() {
    if (!active()) {
        return make_error(ErrorCode::internal, "commit of a transaction that is not active");
    }
    Database* db = std::exchange(m_db, nullptr);
    Status status =
        m_savepoint.empty() ? db->commit() : db->execute("RELEASE SAVEPOINT " + m_savepoint);
    if (!status.ok()) {
        // A failed COMMIT may leave the transaction open (e.g. SQLITE_BUSY, or an aborted
        // PostgreSQL transaction): roll it back so the connection is usable and the outcome is
        // the old state.
        if (m_savepoint.empty() && db->in_transaction()) {
            (void)db->execute("ROLLBACK");
        }
    }
    return status;
}

Status Transaction::rollback() {
    if (!active()) {
        return {};
    }
    Database* db = std::exchange(m_db, nullptr);
    if (m_savepoint.empty()) {
        // An error may already have rolled the transaction back (SQLite does so on some errors).
        return db->in_transaction() ? db->execute("ROLLBACK") : Status{};
    }
    return db->execute("ROLLBACK TO SAVEPOINT " + m_savepoint + "; RELEASE SAVEPOINT " +
                       m_savepoint);
}

}  // namespace pmc::storage

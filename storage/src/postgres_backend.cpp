// The PostgreSQL backend: one database named by a libpq connection URI. The database must
// exist; the catalog's tables are created in it by the first writer (schema.cpp).
#include <libpq-fe.h>

#include <cassert>
#include <charconv>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "backend.hpp"
#include "pmc/storage/transaction.hpp"

namespace pmc::storage::detail {

namespace {

// The key of the advisory lock that write transactions take: one constant for every catalog,
// since a catalog is one database and advisory locks are per database. ("pmc_cat" in ASCII.)
constexpr std::int64_t k_write_lock_key = 0x706d635f636174;

constexpr std::string_view k_disk_full = "53100";

// Parameters are sent typed by what was bound (the built-in types' OIDs, fixed since
// PostgreSQL's first releases), as SQLite's values carry their type: "SELECT ?2 - ?1" works,
// where the server could not infer an untyped parameter's type. NULL stays untyped (0).
constexpr Oid k_int8_oid = 20;
constexpr Oid k_float8_oid = 701;
constexpr Oid k_text_oid = 25;

struct ResultDeleter {
    void operator()(PGresult* result) const { PQclear(result); }
};
using ResultPtr = std::unique_ptr<PGresult, ResultDeleter>;

struct ConnectionDeleter {
    void operator()(PGconn* connection) const { PQfinish(connection); }
};
using ConnectionPtr = std::unique_ptr<PGconn, ConnectionDeleter>;

// libpq's messages end in a newline and put hints on lines of their own ("\n\tIs the server
// running ..."): one line reads better inside ours.
std::string one_line(std::string_view text) {
    std::string line;
    for (const char c : text) {
        if (c == '\n' || c == '\t') {
            if (!line.empty() && line.back() != ' ')
                line += ' ';
        } else {
            line += c;
        }
    }
    while (!line.empty() && line.back() == ' ')
        line.pop_back();
    return line;
}

// SQLite's "?N" and "?" placeholders as PostgreSQL's "$N" ("?" alone takes the next number
// after the largest seen, as in SQLite). String literals, quoted identifiers and comments are
// copied as they are. `parameters` receives the largest number used.
std::string rewrite_placeholders(std::string_view sql, int& parameters) {
    std::string out;
    out.reserve(sql.size() + 8);
    parameters = 0;
    for (std::size_t i = 0; i < sql.size(); ++i) {
        const char c = sql[i];
        if (c == '\'' || c == '"') {
            // '' inside a literal closes and reopens it: copying both halves is the same.
            const std::size_t close = std::min(sql.find(c, i + 1), sql.size() - 1);
            out.append(sql.substr(i, close - i + 1));
            i = close;
        } else if (c == '-' && i + 1 < sql.size() && sql[i + 1] == '-') {
            const std::size_t end = std::min(sql.find('\n', i), sql.size() - 1);
            out.append(sql.substr(i, end - i + 1));
            i = end;
        } else if (c == '?') {
            int number = 0;
            std::size_t digits = i + 1;
            while (digits < sql.size() && sql[digits] >= '0' && sql[digits] <= '9')
                number = number * 10 + (sql[digits++] - '0');
            if (digits == i + 1)
                number = parameters + 1;
            parameters = std::max(parameters, number);
            out += '$';
            out += std::to_string(number);
            i = digits - 1;
        } else {
            out += c;
        }
    }
    return out;
}

class PostgresDatabase;

class PostgresStatement final : public StatementBackend {
  public:
    PostgresStatement(PostgresDatabase& db, std::string sql, int parameters)
        : m_db(&db),
          m_sql(std::move(sql)),
          m_values(static_cast<std::size_t>(parameters)),
          m_types(static_cast<std::size_t>(parameters), 0) {}

    void bind_int(int index, std::int64_t value) override {
        set(index, std::to_string(value), k_int8_oid);
    }
    void bind_double(int index, double value) override {
        // Shortest text that reads back as the same double (the server parses it exactly).
        char text[32];
        const auto written = std::to_chars(text, text + sizeof text, value);
        set(index, std::string(text, written.ptr), k_float8_oid);
    }
    void bind_text(int index, std::string_view value) override {
        set(index, std::string(value), k_text_oid);
    }
    void bind_null(int index) override { set(index, std::nullopt, 0); }

    Result<bool> step() override;
    void reset() override {
        m_result.reset();
        m_row = -1;
        std::fill(m_values.begin(), m_values.end(), std::nullopt);
        std::fill(m_types.begin(), m_types.end(), 0);
        m_bind_error_index = 0;
    }

    bool is_null(int column) const override {
        return PQgetisnull(m_result.get(), m_row, column) != 0;
    }
    std::int64_t column_int(int column) const override;
    double column_double(int column) const override {
        // from_chars, unlike strtod, ignores the locale; it reads "Infinity" and "NaN" too.
        const char* text = PQgetvalue(m_result.get(), m_row, column);
        double value = 0;
        std::from_chars(text, text + PQgetlength(m_result.get(), m_row, column), value);
        return value;
    }
    std::string column_text(int column) const override {
        return std::string(PQgetvalue(m_result.get(), m_row, column),
                           static_cast<std::size_t>(PQgetlength(m_result.get(), m_row, column)));
    }

  private:
    void set(int index, std::optional<std::string> value, Oid type) {
        // An index outside the SQL's placeholders is a bug in our own SQL, caught in tests.
        assert(index >= 1 && static_cast<std::size_t>(index) <= m_values.size());
        if (index < 1 || static_cast<std::size_t>(index) > m_values.size()) {
            m_bind_error_index = m_bind_error_index != 0 ? m_bind_error_index : index;
            return;
        }
        m_values[static_cast<std::size_t>(index - 1)] = std::move(value);
        m_types[static_cast<std::size_t>(index - 1)] = type;
    }

    PostgresDatabase* m_db;
    std::string m_sql;
    std::vector<std::optional<std::string>> m_values;  // unbound: NULL, as in SQLite
    std::vector<Oid> m_types;                          // 0: let the server infer (NULL)
    ResultPtr m_result;                                // of the last run; rows are read from it
    int m_row = -1;
    int m_bind_error_index = 0;  // first out-of-range parameter, reported by step()
};

class PostgresDatabase final : public DatabaseBackend {
  public:
    PostgresDatabase(ConnectionPtr connection, std::string name, int busy_timeout_ms)
        : m_connection(std::move(connection)),
          m_name(std::move(name)),
          m_busy_timeout_ms(busy_timeout_ms) {}

    DatabaseKind kind() const override { return DatabaseKind::postgres; }
    Status execute(std::string_view sql) override;
    Result<std::unique_ptr<StatementBackend>> prepare(std::string_view sql) override {
        int parameters = 0;
        std::string rewritten = rewrite_placeholders(sql, parameters);
        return std::unique_ptr<StatementBackend>(
            std::make_unique<PostgresStatement>(*this, std::move(rewritten), parameters));
    }
    bool in_transaction() const override {
        return PQtransactionStatus(m_connection.get()) != PQTRANS_IDLE;
    }
    Status begin(TransactionKind kind) override;
    Status commit() override;
    Error last_error(std::string_view context) const override {
        return error(context, m_last_sqlstate, m_last_message);
    }

    // Runs `sql` with text parameters; the result when it succeeded, else the error (also kept
    // for last_error()).
    Result<ResultPtr> run(const std::string& sql, const std::vector<Oid>& types,
                          const std::vector<const char*>& values, std::string_view context);
    const std::string& name() const { return m_name; }

  private:
    Error error(std::string_view context, std::string_view sqlstate,
                std::string_view message) const;
    Result<ResultPtr> checked(ResultPtr result, std::string_view context);

    ConnectionPtr m_connection;
    std::string m_name;  // the redacted URI
    int m_busy_timeout_ms;
    std::string m_last_sqlstate, m_last_message;
};

Error PostgresDatabase::error(std::string_view context, std::string_view sqlstate,
                              std::string_view message) const {
    std::string text = m_name + ": " + std::string(context) + ": " + std::string(message);
    if (!sqlstate.empty())
        text += " (SQLSTATE " + std::string(sqlstate) + ")";
    const ErrorCode code = sqlstate == k_disk_full ? ErrorCode::no_space : ErrorCode::io_error;
    return make_error(code, std::move(text));
}

Result<ResultPtr> PostgresDatabase::checked(ResultPtr result, std::string_view context) {
    const ExecStatusType status = result ? PQresultStatus(result.get()) : PGRES_FATAL_ERROR;
    if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK)
        return result;
    const char* sqlstate = result ? PQresultErrorField(result.get(), PG_DIAG_SQLSTATE) : nullptr;
    const char* primary =
        result ? PQresultErrorField(result.get(), PG_DIAG_MESSAGE_PRIMARY) : nullptr;
    m_last_sqlstate = sqlstate != nullptr ? sqlstate : "";
    m_last_message = one_line(primary != nullptr ? primary : PQerrorMessage(m_connection.get()));
    if (PQstatus(m_connection.get()) != CONNECTION_OK)
        m_last_message = "lost the connection: " + m_last_message;
    return last_error(context);
}

Result<ResultPtr> PostgresDatabase::run(const std::string& sql, const std::vector<Oid>& types,
                                        const std::vector<const char*>& values,
                                        std::string_view context) {
    ResultPtr result(PQexecParams(m_connection.get(), sql.c_str(), static_cast<int>(values.size()),
                                  types.data(), values.data(), nullptr, nullptr, 0));
    return checked(std::move(result), context);
}

Status PostgresDatabase::execute(std::string_view sql) {
    // PQexec, unlike PQexecParams, runs several statements in one call.
    const std::string text(sql);
    ResultPtr result(PQexec(m_connection.get(), text.c_str()));
    std::string context = "\"";
    context.append(one_line(std::string_view(text).substr(0, 40))).append("\"");
    PMC_TRY(checked(std::move(result), context));
    return {};
}

Status PostgresDatabase::begin(TransactionKind kind) {
    std::string sql;
    if (kind == TransactionKind::write) {
        // lock_timeout 0 would mean "wait forever"; SQLite's busy timeout 0 means "do not wait".
        const int timeout_ms = std::max(1, m_busy_timeout_ms);
        sql = "BEGIN ISOLATION LEVEL READ COMMITTED; SET LOCAL lock_timeout = " +
              std::to_string(timeout_ms) + "; SELECT pg_advisory_xact_lock(" +
              std::to_string(k_write_lock_key) + ")";
    } else {
        sql = "BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY";
    }
    Status begun = execute(sql);
    if (!begun.ok()) {
        // A statement after BEGIN failed (the lock timed out): leave no aborted transaction.
        if (in_transaction())
            (void)execute("ROLLBACK");
        return kind == TransactionKind::write
                   ? begun.error().with_context("waiting for the catalog's write lock")
                   : begun;
    }
    return {};
}

Status PostgresDatabase::commit() {
    // COMMIT of an aborted transaction "succeeds" as a ROLLBACK: say what happened instead.
    if (PQtransactionStatus(m_connection.get()) == PQTRANS_INERROR) {
        return make_error(ErrorCode::io_error,
                          m_name +
                              ": cannot commit: an earlier statement of the transaction "
                              "failed" +
                              (m_last_message.empty() ? "" : " (" + m_last_message + ")"));
    }
    return execute("COMMIT");
}

Result<bool> PostgresStatement::step() {
    if (m_bind_error_index != 0) {
        return make_error(ErrorCode::internal, m_db->name() + ": cannot bind parameter " +
                                                   std::to_string(m_bind_error_index) +
                                                   ": no such placeholder");
    }
    if (!m_result) {
        std::vector<const char*> values;
        values.reserve(m_values.size());
        for (const std::optional<std::string>& value : m_values)
            values.push_back(value ? value->c_str() : nullptr);
        PMC_TRY_ASSIGN(m_result, m_db->run(m_sql, m_types, values,
                                           "cannot run \"" + m_sql.substr(0, 60) + "\""));
        m_row = -1;
    }
    if (m_row + 1 >= PQntuples(m_result.get())) {
        m_row = PQntuples(m_result.get());
        return false;
    }
    ++m_row;
    return true;
}

std::int64_t PostgresStatement::column_int(int column) const {
    const char* text = PQgetvalue(m_result.get(), m_row, column);
    const int length = PQgetlength(m_result.get(), m_row, column);
    // A boolean column reads as 0/1, as SQLite's comparisons do.
    if (length == 1 && (text[0] == 't' || text[0] == 'f'))
        return text[0] == 't' ? 1 : 0;
    std::int64_t value = 0;
    std::from_chars(text, text + length, value);
    return value;
}

void ignore_notice(void*, const char*) {}

}  // namespace

Result<std::unique_ptr<DatabaseBackend>> open_postgres(const CatalogLocation& location,
                                                       const DatabaseOptions& options) {
    const std::string name = location.display();
    ConnectionPtr connection(PQconnectdb(location.uri().c_str()));
    if (!connection)
        return make_error(ErrorCode::io_error, name + ": cannot connect: out of memory");
    if (PQstatus(connection.get()) != CONNECTION_OK) {
        return make_error(ErrorCode::io_error,
                          name + ": cannot connect: " + one_line(PQerrorMessage(connection.get())));
    }
    // Notices (NOTICE: relation exists, ...) would go to stderr; errors are what we report.
    PQsetNoticeProcessor(connection.get(), ignore_notice, nullptr);
    auto db =
        std::make_unique<PostgresDatabase>(std::move(connection), name, options.busy_timeout_ms);
    if (options.mode == OpenMode::read_only) {
        // The server then refuses every write of this connection, whatever the SQL.
        PMC_TRY(db->execute("SET default_transaction_read_only = on"));
    }
    return std::unique_ptr<DatabaseBackend>(std::move(db));
}

}  // namespace pmc::storage::detail

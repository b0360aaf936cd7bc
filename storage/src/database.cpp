#include "pmc/storage/database.hpp"

#include <utility>

#include "backend.hpp"
#include "pmc/storage/statement.hpp"

namespace pmc::storage {

Result<Database> Database::open(const CatalogLocation& location, const DatabaseOptions& options) {
    if (location.empty())
        return make_error(ErrorCode::invalid_argument, "no catalog location given");
    Result<std::unique_ptr<detail::DatabaseBackend>> backend =
        location.is_postgres() ? detail::open_postgres(location, options)
                               : detail::open_sqlite(location.sqlite_path(), options);
    PMC_TRY_ASSIGN(std::unique_ptr<detail::DatabaseBackend> opened, std::move(backend));
    return Database(std::move(opened), location);
}

Database::Database(std::unique_ptr<detail::DatabaseBackend> backend, CatalogLocation location)
    : m_backend(std::move(backend)), m_location(std::move(location)) {}

Database::Database(Database&& other) noexcept = default;
Database& Database::operator=(Database&& other) noexcept = default;
Database::~Database() = default;

DatabaseKind Database::kind() const {
    return m_backend->kind();
}

Status Database::execute(std::string_view sql) {
    return m_backend->execute(sql);
}

Result<Statement> Database::prepare(std::string_view sql) {
    PMC_TRY_ASSIGN(std::unique_ptr<detail::StatementBackend> statement, m_backend->prepare(sql));
    return Statement(std::move(statement));
}

Result<std::int64_t> Database::query_int(std::string_view sql) {
    PMC_TRY_ASSIGN(Statement statement, prepare(sql));
    PMC_TRY_ASSIGN(const bool has_row, statement.step());
    if (!has_row) {
        return make_error(ErrorCode::internal,
                          name() + ": no row from \"" + std::string(sql) + "\"");
    }
    return statement.column_int(0);
}

bool Database::in_transaction() const {
    return m_backend->in_transaction();
}

Status Database::begin(TransactionKind kind) {
    return m_backend->begin(kind);
}

Status Database::commit() {
    return m_backend->commit();
}

Error Database::last_error(std::string_view context) const {
    return m_backend->last_error(context);
}

}  // namespace pmc::storage

#pragma once
// The interface Database and Statement forward to: one implementation per catalog backend
// (sqlite_backend.cpp, postgres_backend.cpp). SQL reaches a backend as written, with SQLite's
// placeholders ("?" or "?N"); the PostgreSQL backend rewrites them. Everything a backend reports
// is an Error naming the catalog by its display form (CatalogLocation::display()).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"
#include "pmc/storage/catalog_location.hpp"
#include "pmc/storage/database.hpp"

namespace pmc::storage::detail {

class StatementBackend {
  public:
    virtual ~StatementBackend() = default;

    // Parameters are 1-based. A bind error is kept and returned by the next step().
    virtual void bind_int(int index, std::int64_t value) = 0;
    virtual void bind_double(int index, double value) = 0;
    virtual void bind_text(int index, std::string_view value) = 0;  // copied
    virtual void bind_null(int index) = 0;

    virtual Result<bool> step() = 0;  // true: a row is available
    virtual void reset() = 0;         // ready to run again; bindings cleared (NULL)

    // Columns are 0-based, of the current row.
    virtual bool is_null(int column) const = 0;
    virtual std::int64_t column_int(int column) const = 0;
    virtual double column_double(int column) const = 0;
    virtual std::string column_text(int column) const = 0;
};

class DatabaseBackend {
  public:
    virtual ~DatabaseBackend() = default;

    virtual DatabaseKind kind() const = 0;
    virtual Status execute(std::string_view sql) = 0;
    virtual Result<std::unique_ptr<StatementBackend>> prepare(std::string_view sql) = 0;
    virtual bool in_transaction() const = 0;
    // Outermost transactions only (savepoints are the same SQL on every backend).
    virtual Status begin(TransactionKind kind) = 0;
    virtual Status commit() = 0;
    virtual Error last_error(std::string_view context) const = 0;
};

Result<std::unique_ptr<DatabaseBackend>> open_sqlite(const std::filesystem::path& path,
                                                     const DatabaseOptions& options);
Result<std::unique_ptr<DatabaseBackend>> open_postgres(const CatalogLocation& location,
                                                       const DatabaseOptions& options);

}  // namespace pmc::storage::detail

#pragma once
// RAII over a prepared statement of either backend (database.hpp). Parameters are 1-based
// (SQLite's convention), columns 0-based. Binding never fails silently: a bind error is kept
// and returned by the next step(). Integers are signed 64-bit on both backends: unsigned values
// above INT64_MAX are a caller bug (asserted) — counts and sizes never get there.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"

namespace pmc::storage {

class Database;

namespace detail {
class StatementBackend;
}

class Statement {
  public:
    Statement(Statement&& other) noexcept;
    Statement& operator=(Statement&& other) noexcept;
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;
    ~Statement();

    Statement& bind(int index, std::int64_t value);
    Statement& bind(int index, std::uint64_t value);
    Statement& bind(int index, int value) { return bind(index, std::int64_t{value}); }
    Statement& bind(int index, std::uint32_t value) { return bind(index, std::int64_t{value}); }
    Statement& bind(int index, double value);
    Statement& bind(int index, std::string_view value);  // copied
    Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
    Statement& bind(int index, const std::string& value) {
        return bind(index, std::string_view(value));
    }
    Statement& bind_null(int index);
    template <typename T>
    Statement& bind(int index, const std::optional<T>& value) {
        return value ? bind(index, *value) : bind_null(index);
    }

    // Advances: true when a row is available, false when the statement is done.
    Result<bool> step();
    // Steps to completion, ignoring rows (INSERT, UPDATE, DELETE).
    Status run();
    // Ready to run again with new bindings (the old ones are cleared).
    void reset();

    bool is_null(int column) const;
    std::int64_t column_int(int column) const;
    std::uint64_t column_uint(int column) const;  // asserts the value is not negative
    double column_double(int column) const;
    std::string column_text(int column) const;
    std::optional<std::int64_t> column_optional_int(int column) const;
    std::optional<std::uint64_t> column_optional_uint(int column) const;
    std::optional<double> column_optional_double(int column) const;
    std::optional<std::string> column_optional_text(int column) const;

  private:
    friend class Database;
    explicit Statement(std::unique_ptr<detail::StatementBackend> backend);

    std::unique_ptr<detail::StatementBackend> m_backend;
};

}  // namespace pmc::storage

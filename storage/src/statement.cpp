#include "pmc/storage/statement.hpp"

#include <sqlite3.h>

#include <cassert>
#include <limits>
#include <utility>

#include "pmc/storage/database.hpp"

namespace pmc::storage {

Statement::Statement(Statement&& other) noexcept
    : m_db(other.m_db),
      m_stmt(std::exchange(other.m_stmt, nullptr)),
      m_bind_error(other.m_bind_error),
      m_bind_error_index(other.m_bind_error_index) {}

Statement& Statement::operator=(Statement&& other) noexcept {
    if (this != &other) {
        sqlite3_finalize(m_stmt);
        m_db = other.m_db;
        m_stmt = std::exchange(other.m_stmt, nullptr);
        m_bind_error = other.m_bind_error;
        m_bind_error_index = other.m_bind_error_index;
    }
    return *this;
}

Statement::~Statement() {
    sqlite3_finalize(m_stmt);
}

void Statement::note_bind(int rc, int index) {
    // SQLITE_RANGE would be a wrong index in our own SQL: a bug, caught in tests.
    assert(rc != SQLITE_RANGE);
    if (rc != SQLITE_OK && m_bind_error == 0) {
        m_bind_error = rc;
        m_bind_error_index = index;
    }
}

Statement& Statement::bind(int index, std::int64_t value) {
    note_bind(sqlite3_bind_int64(m_stmt, index, value), index);
    return *this;
}

Statement& Statement::bind(int index, std::uint64_t value) {
    assert(value <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()));
    return bind(index, static_cast<std::int64_t>(value));
}

Statement& Statement::bind(int index, double value) {
    note_bind(sqlite3_bind_double(m_stmt, index, value), index);
    return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
    note_bind(sqlite3_bind_text64(m_stmt, index, value.data(), value.size(), SQLITE_TRANSIENT,
                                  SQLITE_UTF8),
              index);
    return *this;
}

Statement& Statement::bind_null(int index) {
    note_bind(sqlite3_bind_null(m_stmt, index), index);
    return *this;
}

Result<bool> Statement::step() {
    if (m_bind_error != 0) {
        return make_error(ErrorCode::internal, m_db->path().string() + ": cannot bind parameter " +
                                                   std::to_string(m_bind_error_index) + ": " +
                                                   sqlite3_errstr(m_bind_error));
    }
    const int rc = sqlite3_step(m_stmt);
    if (rc == SQLITE_ROW) {
        return true;
    }
    if (rc == SQLITE_DONE) {
        return false;
    }
    const char* sql = sqlite3_sql(m_stmt);
    return m_db->last_error(std::string("cannot run \"") + std::string(sql).substr(0, 60) + "\"");
}

Status Statement::run() {
    while (true) {
        PMC_TRY_ASSIGN(const bool has_row, step());
        if (!has_row) {
            return {};
        }
    }
}

void Statement::reset() {
    sqlite3_reset(m_stmt);
    sqlite3_clear_bindings(m_stmt);
    m_bind_error = 0;
    m_bind_error_index = 0;
}

bool Statement::is_null(int column) const {
    return sqlite3_column_type(m_stmt, column) == SQLITE_NULL;
}

std::int64_t Statement::column_int(int column) const {
    return sqlite3_column_int64(m_stmt, column);
}

std::uint64_t Statement::column_uint(int column) const {
    const std::int64_t value = column_int(column);
    assert(value >= 0);
    return static_cast<std::uint64_t>(value);
}

double Statement::column_double(int column) const {
    return sqlite3_column_double(m_stmt, column);
}

std::string Statement::column_text(int column) const {
    const auto* text = sqlite3_column_text(m_stmt, column);
    const int size = sqlite3_column_bytes(m_stmt, column);
    if (text == nullptr) {
        return {};
    }
    return std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(size));
}

std::optional<std::int64_t> Statement::column_optional_int(int column) const {
    if (is_null(column)) {
        return std::nullopt;
    }
    return column_int(column);
}

std::optional<std::uint64_t> Statement::column_optional_uint(int column) const {
    if (is_null(column)) {
        return std::nullopt;
    }
    return column_uint(column);
}

std::optional<double> Statement::column_optional_double(int column) const {
    if (is_null(column)) {
        return std::nullopt;
    }
    return column_double(column);
}

std::optional<std::string> Statement::column_optional_text(int column) const {
    if (is_null(column)) {
        return std::nullopt;
    }
    return column_text(column);
}

}  // namespace pmc::storage

#include "pmc/storage/statement.hpp"

#include <cassert>
#include <limits>
#include <utility>

#include "backend.hpp"

namespace pmc::storage {

Statement::Statement(std::unique_ptr<detail::StatementBackend> backend)
    : m_backend(std::move(backend)) {}

Statement::Statement(Statement&& other) noexcept = default;
Statement& Statement::operator=(Statement&& other) noexcept = default;
Statement::~Statement() = default;

Statement& Statement::bind(int index, std::int64_t value) {
    m_backend->bind_int(index, value);
    return *this;
}

Statement& Statement::bind(int index, std::uint64_t value) {
    assert(value <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()));
    return bind(index, static_cast<std::int64_t>(value));
}

Statement& Statement::bind(int index, double value) {
    m_backend->bind_double(index, value);
    return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
    m_backend->bind_text(index, value);
    return *this;
}

Statement& Statement::bind_null(int index) {
    m_backend->bind_null(index);
    return *this;
}

Result<bool> Statement::step() {
    return m_backend->step();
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
    m_backend->reset();
}

bool Statement::is_null(int column) const {
    return m_backend->is_null(column);
}

std::int64_t Statement::column_int(int column) const {
    return m_backend->column_int(column);
}

std::uint64_t Statement::column_uint(int column) const {
    const std::int64_t value = column_int(column);
    assert(value >= 0);
    return static_cast<std::uint64_t>(value);
}

double Statement::column_double(int column) const {
    return m_backend->column_double(column);
}

std::string Statement::column_text(int column) const {
    return m_backend->column_text(column);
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

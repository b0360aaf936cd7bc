#pragma once
// Errors as values. Nothing throws across the codec's boundary: every fallible function
// returns Result<T> (or Status), whose Error carries a code for programs and a message for
// people. Messages name the file (when the caller gave one), the element and the problem.

#include <cassert>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

namespace pmc {

enum class ErrorCode {
    invalid_argument,     // the caller passed options or values outside their contract
    io_error,             // a file could not be opened, read, written or renamed
    no_space,             // a write failed because the file system is full (ENOSPC, EDQUOT)
    parse_error,          // a mesh file is malformed (header, body, counts)
    invalid_mesh,         // well-formed file, but the mesh breaks a rule (index, NaN, face)
    non_manifold,         // the mesh is not a 2-manifold the codec accepts
    corrupt_stream,       // a stream fails a checksum or holds impossible values
    truncated_stream,     // a stream ends before the part that was asked for
    unsupported_version,  // a stream written by an unknown format version
    limit_exceeded,       // a count beyond what the caller's limits allow
    not_found,            // a named entry does not exist
    internal,             // a bug: an invariant did not hold
};

const char* error_code_name(ErrorCode code);

struct Error {
    ErrorCode code = ErrorCode::internal;
    std::string message;

    // "message" prefixed by "context: "; used to add the file name as an error bubbles up.
    Error with_context(const std::string& context) const {
        return Error{code, context.empty() ? message : context + ": " + message};
    }
};

inline Error make_error(ErrorCode code, std::string message) {
    return Error{code, std::move(message)};
}

template <typename T>
class [[nodiscard]] Result {
  public:
    Result(T value) : m_data(std::in_place_index<0>, std::move(value)) {}
    Result(Error error) : m_data(std::in_place_index<1>, std::move(error)) {}

    bool ok() const { return m_data.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & {
        assert(ok());
        return std::get<0>(m_data);
    }
    const T& value() const& {
        assert(ok());
        return std::get<0>(m_data);
    }
    T&& value() && {
        assert(ok());
        return std::get<0>(std::move(m_data));
    }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const {
        assert(!ok());
        return std::get<1>(m_data);
    }

  private:
    std::variant<T, Error> m_data;
};

template <>
class [[nodiscard]] Result<void> {
  public:
    Result() = default;
    Result(Error error) : m_error(std::move(error)), m_failed(true) {}

    bool ok() const { return !m_failed; }
    explicit operator bool() const { return ok(); }
    const Error& error() const {
        assert(m_failed);
        return m_error;
    }

  private:
    Error m_error;
    bool m_failed = false;
};

using Status = Result<void>;

}  // namespace pmc

#define PMC_CONCAT_INNER(a, b) a##b
#define PMC_CONCAT(a, b) PMC_CONCAT_INNER(a, b)

// PMC_TRY(expr): evaluate a Status/Result; return its error from the enclosing function.
#define PMC_TRY(expr)                                     \
    do {                                                  \
        auto&& pmc_try_result_ = (expr);                  \
        if (!pmc_try_result_.ok())                        \
            return ::pmc::Error(pmc_try_result_.error()); \
    } while (false)

// PMC_TRY_ASSIGN(decl, expr): `decl = value` of a Result, or return its error.
#define PMC_TRY_ASSIGN(decl, expr) PMC_TRY_ASSIGN_IMPL(PMC_CONCAT(pmc_try_, __LINE__), decl, expr)
#define PMC_TRY_ASSIGN_IMPL(tmp, decl, expr) \
    auto tmp = (expr);                       \
    if (!tmp.ok())                           \
        return ::pmc::Error(tmp.error());    \
    decl = std::move(tmp).value()

#pragma once
// Where a catalog lives: a SQLite file, or a PostgreSQL database named by a libpq connection URI.
// A location string that starts with "postgresql://" or "postgres://" is a URI and is kept exactly
// as given (never made absolute or normalized as a path: "//" and "?host=/dir" must survive);
// anything else is a SQLite file path. Every place a catalog is named (--db, $PMC_DB, pmcd's
// config) goes through this type, so the rule is applied once.
//
// display() is the form for messages and logs: the path, or the URI with any password (in the
// user info or a password= parameter) replaced by "***". No message built from a location may
// use uri() directly.

#include <filesystem>
#include <string>
#include <string_view>

namespace pmc::storage {

// Whether `text` is a PostgreSQL connection URI (by its scheme, case-sensitive as libpq's is).
bool is_postgres_uri(std::string_view text);

// `uri` with the password of its user info and of any password= parameter replaced by "***".
std::string redact_password(std::string_view uri);

class CatalogLocation {
  public:
    CatalogLocation() = default;  // empty(): "no location given"
    // Implicit on purpose: every place that named a catalog by path keeps compiling, and a path
    // that holds a URI (a flag parsed into std::filesystem::path) is recognized as one.
    CatalogLocation(std::string_view text);  // NOLINT(google-explicit-constructor)
    CatalogLocation(const std::string& text) : CatalogLocation(std::string_view(text)) {}
    CatalogLocation(const char* text) : CatalogLocation(std::string_view(text)) {}
    CatalogLocation(const std::filesystem::path& path) : CatalogLocation(path.native()) {}

    bool empty() const { return m_text.empty(); }
    bool is_postgres() const { return m_postgres; }
    // The SQLite file (asserts !is_postgres()).
    std::filesystem::path sqlite_path() const;
    // The connection URI, password included: for libpq only (asserts is_postgres()).
    const std::string& uri() const;
    // The path or the redacted URI (see above).
    std::string display() const;

    bool operator==(const CatalogLocation&) const = default;

  private:
    std::string m_text;
    bool m_postgres = false;
};

}  // namespace pmc::storage

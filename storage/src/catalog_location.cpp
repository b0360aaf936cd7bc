#include "pmc/storage/catalog_location.hpp"

#include <cassert>

namespace pmc::storage {

namespace {

constexpr std::string_view k_redacted = "***";

// Replaces the value of every "password=" parameter in the query part (after '?').
void redact_query_password(std::string& uri) {
    const std::size_t query = uri.find('?');
    if (query == std::string::npos)
        return;
    constexpr std::string_view k_key = "password=";
    std::size_t at = query + 1;
    while (at < uri.size()) {
        const std::size_t end = std::min(uri.find('&', at), uri.size());
        if (std::string_view(uri).substr(at, end - at).starts_with(k_key)) {
            const std::size_t value = at + k_key.size();
            uri.replace(value, end - value, k_redacted);
            at = value + k_redacted.size() + 1;
        } else {
            at = end + 1;
        }
    }
}

}  // namespace

bool is_postgres_uri(std::string_view text) {
    return text.starts_with("postgresql://") || text.starts_with("postgres://");
}

std::string redact_password(std::string_view uri) {
    std::string shown(uri);
    const std::size_t scheme_end = shown.find("://");
    if (scheme_end == std::string::npos)
        return shown;
    // The authority ends at the path, the query or the fragment; its user info at the last '@'
    // (a password may itself hold '@' only percent-encoded, but be generous).
    const std::size_t authority = scheme_end + 3;
    const std::size_t authority_end = std::min(shown.find_first_of("/?#", authority), shown.size());
    const std::size_t at_sign = shown.rfind('@', authority_end);
    if (at_sign != std::string::npos && at_sign >= authority) {
        const std::size_t colon = shown.find(':', authority);
        if (colon < at_sign)
            shown.replace(colon + 1, at_sign - colon - 1, k_redacted);
    }
    redact_query_password(shown);
    return shown;
}

CatalogLocation::CatalogLocation(std::string_view text)
    : m_text(text), m_postgres(is_postgres_uri(text)) {}

std::filesystem::path CatalogLocation::sqlite_path() const {
    assert(!m_postgres);
    return m_text;
}

const std::string& CatalogLocation::uri() const {
    assert(m_postgres);
    return m_text;
}

std::string CatalogLocation::display() const {
    return m_postgres ? redact_password(m_text) : m_text;
}

}  // namespace pmc::storage

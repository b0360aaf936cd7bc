#pragma once
// What `pmc serve` answers, by path (GET and HEAD; anything else is 405):
//   /                          the viewer (index.html), and /<file> its other files
//   /api/models[?offset=&limit=]  {"total", "offset", "limit", "models": [pmc list --json objects]}
//                              ordered by name; limit 1..1000, default 100
//   /api/models/<name>         the `pmc show --json` object (name percent-encoded; exact, else a
//                              unique suffix, as `pmc show` finds it) plus "stream_url"
//   /streams/<hash>.pmc        a stored stream, with ranges (stream_response.hpp)
// Errors are JSON {"error": message} under /api, text elsewhere: 400 for a malformed target or
// query, 404 for an unknown path, model or stream, 500 when the catalog or store fails.
//
// Thread-safety: handle() may be called from several threads; the catalog (one SQLite
// connection) is used under a mutex, the store needs none.

#include <mutex>

#include "http_message.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/stream_store.hpp"
#include "static_files.hpp"

namespace pmc::cli::serve {

inline constexpr std::size_t k_default_page = 100;
inline constexpr std::size_t k_max_page = 1000;

class Router {
  public:
    Router(storage::Catalog catalog, storage::StreamStore store, StaticFiles files)
        : m_catalog(std::move(catalog)), m_store(std::move(store)), m_files(std::move(files)) {}

    HttpResponse handle(const HttpRequest& request);

  private:
    HttpResponse list_models(const HttpRequest& request, std::string_view query);
    HttpResponse show_model(const HttpRequest& request, std::string_view encoded_name);
    HttpResponse stream(const HttpRequest& request, std::string_view location);

    std::mutex m_catalog_mutex;
    storage::Catalog m_catalog;
    storage::StreamStore m_store;
    StaticFiles m_files;
};

}  // namespace pmc::cli::serve

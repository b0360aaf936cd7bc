#pragma once
// The HTTP/1.1 server under `pmc serve`: Boost.Beast over Asio. It parses requests, hands each
// to a RequestHandler and writes the answer back; what is answered is the handler's business
// (router.hpp). It enforces the limits that keep one client from exhausting the server:
//   - at most max_connections open connections; one more is answered 503 and closed;
//   - a request's header block (request line included) at most max_header_bytes, else 431;
//     a request with a body is refused (413: nothing here takes one);
//   - a connection that sends no complete request within request_timeout is closed (this
//     bounds slow senders), and so is one idle that long between requests.
// stop() (or SIGTERM / SIGINT while run() is serving with StopSignals::handle) stops accepting,
// closes idle connections, lets answers being written finish, and makes run() return once
// every connection is closed or after a grace period of two seconds.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "http_message.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::cli::serve {

struct ServerLimits {
    std::size_t max_connections = 256;
    std::size_t max_header_bytes = 8 * 1024;
    std::chrono::milliseconds request_timeout{15'000};
};

struct ServerOptions {
    std::string address = "127.0.0.1";  // loopback unless told otherwise
    std::uint16_t port = 8080;          // 0: any free port (see HttpServer::port)
    unsigned threads = 1;
    ServerLimits limits;
};

using RequestHandler = std::function<HttpResponse(const HttpRequest&)>;

enum class StopSignals { handle, ignore };

class HttpServer {
  public:
    // Binds and listens. invalid_argument for an address that does not parse, io_error (with
    // the system's reason) when the address cannot be bound.
    static Result<std::unique_ptr<HttpServer>> listen(const ServerOptions& options,
                                                      RequestHandler handler);
    ~HttpServer();

    std::uint16_t port() const;
    std::string address() const;

    // Serves on options.threads threads (this one included) until stopped.
    void run(StopSignals signals = StopSignals::handle);
    // Thread-safe; may be called before, during or after run().
    void stop();

    struct State;

  private:
    explicit HttpServer(std::unique_ptr<State> state);
    std::unique_ptr<State> m_state;
};

}  // namespace pmc::cli::serve

#include "http_server.hpp"

#include <atomic>
#include <csignal>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>
#include <vector>

#include <spdlog/spdlog.h>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace pmc::cli::serve {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

namespace {

class Session;

constexpr std::chrono::seconds k_stop_grace{2};

}  // namespace

struct HttpServer::State {
    State(ServerOptions server_options, RequestHandler request_handler)
        : options(std::move(server_options)),
          handler(std::move(request_handler)),
          acceptor(asio::make_strand(io)),
          signals(io),
          grace(io) {}

    void accept_next();
    void on_accept(beast::error_code error, tcp::socket socket);
    void begin_stop();
    void forget(Session* session);

    void wait_for_sessions(std::chrono::steady_clock::time_point deadline);

    ServerOptions options;
    RequestHandler handler;
    // Before `io`: sessions still queued in `io` when it is destroyed unregister themselves.
    std::mutex sessions_mutex;  // guards `sessions`
    std::unordered_map<Session*, std::weak_ptr<Session>> sessions;
    std::atomic<bool> stopping{false};

    asio::io_context io;
    tcp::acceptor acceptor;
    asio::signal_set signals;
    asio::steady_timer grace;
};

namespace {

const char* method_text(const HttpRequest& request) {
    switch (request.method) {
        case Method::get:
            return "GET";
        case Method::head:
            return "HEAD";
        default:
            return "other";
    }
}

std::optional<std::string> header_of(const http::request<http::empty_body>& request,
                                     http::field field) {
    const auto found = request.find(field);
    if (found == request.end()) {
        return std::nullopt;
    }
    return std::string(found->value());
}

HttpRequest to_request(const http::request<http::empty_body>& message) {
    HttpRequest request;
    request.method = message.method() == http::verb::get    ? Method::get
                     : message.method() == http::verb::head ? Method::head
                                                            : Method::other;
    request.target = std::string(message.target());
    request.range = header_of(message, http::field::range);
    request.if_range = header_of(message, http::field::if_range);
    request.if_match = header_of(message, http::field::if_match);
    request.if_none_match = header_of(message, http::field::if_none_match);
    return request;
}

// One connection: read a request, answer it, repeat while keep-alive holds. Every handler
// runs on the connection's strand, so a Session is never touched by two threads at once.
class Session : public std::enable_shared_from_this<Session> {
  public:
    Session(tcp::socket socket, HttpServer::State& server)
        : m_stream(std::move(socket)), m_server(server) {
        beast::error_code ignored;
        m_peer = m_stream.socket().remote_endpoint(ignored).address().to_string();
        m_stream.socket().set_option(tcp::no_delay(true), ignored);
    }
    ~Session() { m_server.forget(this); }

    void start() {
        asio::dispatch(m_stream.get_executor(), [self = shared_from_this()] { self->read_next(); });
    }

    // From stop(): closes the connection unless an answer is being written (that one closes
    // itself once written, as it sees `stopping`).
    void close_if_idle() {
        asio::dispatch(m_stream.get_executor(), [self = shared_from_this()] {
            if (!self->m_writing) {
                self->close();
            }
        });
    }

  private:
    void read_next() {
        if (m_server.stopping) {
            close();
            return;
        }
        m_parser.emplace();
        m_parser->header_limit(
            static_cast<std::uint32_t>(m_server.options.limits.max_header_bytes));
        m_stream.expires_after(m_server.options.limits.request_timeout);
        http::async_read(m_stream, m_buffer, *m_parser,
                         [self = shared_from_this()](beast::error_code error, std::size_t) {
                             self->on_read(error);
                         });
    }

    void on_read(beast::error_code error) {
        if (error == http::error::header_limit) {
            refuse(431, "request header fields too large");
        } else if (error == http::error::unexpected_body || error == http::error::body_limit) {
            refuse(413, "requests with a body are not accepted");
        } else if (error &&
                   error.category() ==
                       http::make_error_code(http::error::end_of_stream).category() &&
                   error != http::error::end_of_stream && error != http::error::partial_message) {
            refuse(400, "malformed request: " + error.message());
        } else if (error) {
            close();  // the peer went away, timed out, or the server is stopping
        } else {
            answer();
        }
    }

    void answer() {
        const http::request<http::empty_body>& message = m_parser->get();
        const HttpRequest request = to_request(message);
        HttpResponse response;
        try {
            response = m_server.handler(request);
        } catch (const std::exception& e) {
            spdlog::error("{} {}: {}", method_text(request), request.target, e.what());
            response = text_response(500, "internal error", request.method);
        }
        spdlog::info("{} {} {} {} {}", m_peer, method_text(request), request.target,
                     response.status, response.content_length);
        write(std::move(response), message.version(), message.keep_alive());
    }

    void refuse(unsigned status, const std::string& why) {
        spdlog::info("{} refused: {} {}", m_peer, status, why);
        write(text_response(status, why, Method::get), 11, false);
    }

    void write(HttpResponse response, unsigned version, bool keep_alive) {
        auto message = std::make_shared<http::response<http::string_body>>(
            static_cast<http::status>(response.status), version);
        for (auto& [name, value] : response.headers) {
            message->set(name, value);
        }
        message->set("X-Content-Type-Options", "nosniff");
        const bool no_content = response.status == 304 || response.status == 204;
        if (!no_content) {
            message->set(http::field::content_length, std::to_string(response.content_length));
        }
        message->body() = std::move(response.body);
        message->keep_alive(keep_alive && !m_server.stopping);
        m_writing = true;
        m_stream.expires_after(m_server.options.limits.request_timeout);
        http::async_write(
            m_stream, *message,
            [self = shared_from_this(), message](beast::error_code error, std::size_t) {
                self->m_writing = false;
                if (error || !message->keep_alive()) {
                    self->close();
                } else {
                    self->read_next();
                }
            });
    }

    void close() {
        beast::error_code ignored;
        m_stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
        m_stream.close();
    }

    beast::tcp_stream m_stream;
    beast::flat_buffer m_buffer;
    std::optional<http::request_parser<http::empty_body>> m_parser;
    HttpServer::State& m_server;
    std::string m_peer;
    bool m_writing = false;
};

}  // namespace

void HttpServer::State::accept_next() {
    acceptor.async_accept(asio::make_strand(io),
                          [this](beast::error_code error, tcp::socket socket) {
                              on_accept(error, std::move(socket));
                          });
}

void HttpServer::State::on_accept(beast::error_code error, tcp::socket socket) {
    if (stopping || error == asio::error::operation_aborted) {
        return;
    }
    if (error) {
        spdlog::warn("accept failed: {}", error.message());  // e.g. out of descriptors
    } else {
        std::unique_lock lock(sessions_mutex);
        if (sessions.size() >= options.limits.max_connections) {
            lock.unlock();
            static constexpr std::string_view k_busy =
                "HTTP/1.1 503 Service Unavailable\r\nRetry-After: 1\r\nContent-Length: 0\r\n"
                "Connection: close\r\n\r\n";
            beast::error_code ignored;
            socket.non_blocking(true, ignored);
            socket.write_some(asio::buffer(k_busy), ignored);  // a fresh socket's buffer is empty
            socket.close(ignored);
            spdlog::warn("refused a connection: {} connections open",
                         options.limits.max_connections);
        } else {
            auto session = std::make_shared<Session>(std::move(socket), *this);
            sessions.emplace(session.get(), session);
            lock.unlock();
            session->start();
        }
    }
    accept_next();
}

void HttpServer::State::forget(Session* session) {
    std::lock_guard lock(sessions_mutex);
    sessions.erase(session);
}

// Polls until the last connection has closed (run() then returns, out of work) or the
// deadline passes (answers still unwritten then are abandoned).
void HttpServer::State::wait_for_sessions(std::chrono::steady_clock::time_point deadline) {
    {
        std::lock_guard lock(sessions_mutex);
        if (sessions.empty()) {
            return;
        }
    }
    if (std::chrono::steady_clock::now() >= deadline) {
        spdlog::warn("stopping with answers still being written");
        io.stop();
        return;
    }
    grace.expires_after(std::chrono::milliseconds(20));
    grace.async_wait([this, deadline](beast::error_code error) {
        if (!error) {
            wait_for_sessions(deadline);
        }
    });
}

void HttpServer::State::begin_stop() {
    if (stopping.exchange(true)) {
        return;
    }
    asio::post(acceptor.get_executor(), [this] {
        beast::error_code ignored;
        acceptor.close(ignored);
    });
    signals.cancel();
    std::vector<std::shared_ptr<Session>> open;
    {
        std::lock_guard lock(sessions_mutex);
        for (auto& [raw, weak] : sessions) {
            if (auto session = weak.lock()) {
                open.push_back(std::move(session));
            }
        }
    }
    for (const auto& session : open) {
        session->close_if_idle();
    }
    wait_for_sessions(std::chrono::steady_clock::now() + k_stop_grace);
}

HttpServer::HttpServer(std::unique_ptr<State> state) : m_state(std::move(state)) {}

HttpServer::~HttpServer() {
    m_state->io.stop();
}

Result<std::unique_ptr<HttpServer>> HttpServer::listen(const ServerOptions& options,
                                                       RequestHandler handler) {
    beast::error_code error;
    const asio::ip::address address = asio::ip::make_address(options.address, error);
    if (error) {
        return make_error(ErrorCode::invalid_argument,
                          "\"" + options.address + "\" is not an IP address");
    }
    auto state = std::make_unique<State>(options, std::move(handler));
    const tcp::endpoint endpoint(address, options.port);
    const std::string where = options.address + ":" + std::to_string(options.port);
    tcp::acceptor& acceptor = state->acceptor;
    if (acceptor.open(endpoint.protocol(), error) ||
        acceptor.set_option(asio::socket_base::reuse_address(true), error) ||
        acceptor.bind(endpoint, error) ||
        acceptor.listen(asio::socket_base::max_listen_connections, error)) {
        return make_error(ErrorCode::io_error,
                          "cannot listen on " + where + ": " + error.message());
    }
    return std::unique_ptr<HttpServer>(new HttpServer(std::move(state)));
}

std::uint16_t HttpServer::port() const {
    beast::error_code ignored;
    return m_state->acceptor.local_endpoint(ignored).port();
}

std::string HttpServer::address() const {
    beast::error_code ignored;
    return m_state->acceptor.local_endpoint(ignored).address().to_string();
}

void HttpServer::run(StopSignals signals) {
    State& state = *m_state;
    if (signals == StopSignals::handle) {
        state.signals.add(SIGTERM);
        state.signals.add(SIGINT);
        state.signals.async_wait([&state](beast::error_code error, int number) {
            if (!error) {
                spdlog::info("signal {}: stopping", number);
                state.begin_stop();
            }
        });
    }
    if (!state.stopping) {
        state.accept_next();
    }
    std::vector<std::thread> helpers;
    for (unsigned i = 1; i < state.options.threads; ++i) {
        helpers.emplace_back([&state] { state.io.run(); });
    }
    state.io.run();
    for (std::thread& helper : helpers) {
        helper.join();
    }
}

void HttpServer::stop() {
    asio::post(m_state->io, [state = m_state.get()] { state->begin_stop(); });
}

}  // namespace pmc::cli::serve

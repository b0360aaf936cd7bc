#pragma once
// A minimal HTTP/1.1 client over a raw loopback socket for the server tests: it sends exactly
// the bytes a test writes (malformed requests included) and returns what came back, so the
// tests see the server's answer on the wire, not a library's reading of it.

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace pmc::test {

struct WireResponse {
    int status = 0;
    std::map<std::string, std::string> headers;  // names lower-cased; the first of each
    std::string body;                            // everything after the header block
    bool has(const std::string& name) const { return headers.count(name) > 0; }
    std::string header(const std::string& name) const {
        const auto found = headers.find(name);
        return found == headers.end() ? std::string() : found->second;
    }
};

// A connected socket to 127.0.0.1:port, closed on destruction.
class Connection {
  public:
    explicit Connection(std::uint16_t port);
    ~Connection();
    Connection(const Connection&) = delete;
    Connection& operator=(const Connection&) = delete;

    void send(std::string_view bytes);
    // Everything the server sends until it closes the connection (or `timeout` passes).
    std::string read_until_closed(std::chrono::milliseconds timeout = std::chrono::seconds(10));
    // Whether the server closed the connection within `timeout` (reading and dropping bytes).
    bool closed_within(std::chrono::milliseconds timeout);

  private:
    int m_fd = -1;
};

// Parses one response (status line, headers, the rest as body).
WireResponse parse_response(const std::string& wire);

// Sends `request` (which should carry "Connection: close") and parses the answer.
WireResponse exchange(std::uint16_t port, std::string_view request);

// "GET <target> HTTP/1.1" with Host, Connection: close and the extra header lines given.
std::string get_request(std::string_view target, const std::vector<std::string>& headers = {},
                        std::string_view method = "GET");

}  // namespace pmc::test

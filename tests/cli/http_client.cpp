#include "http_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <stdexcept>

namespace pmc::test {

Connection::Connection(std::uint16_t port) {
    m_fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (m_fd < 0 ||
        ::connect(m_fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
        throw std::runtime_error("cannot connect to 127.0.0.1:" + std::to_string(port));
    }
}

Connection::~Connection() {
    if (m_fd >= 0) {
        ::close(m_fd);
    }
}

void Connection::send(std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t sent = ::send(m_fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
        if (sent <= 0) {
            throw std::runtime_error("send failed");
        }
        bytes.remove_prefix(static_cast<std::size_t>(sent));
    }
}

std::string Connection::read_until_closed(std::chrono::milliseconds timeout) {
    std::string received;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    char buffer[65536];
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        pollfd wait{m_fd, POLLIN, 0};
        if (left.count() <= 0 || ::poll(&wait, 1, static_cast<int>(left.count())) <= 0) {
            return received;
        }
        const ssize_t got = ::recv(m_fd, buffer, sizeof buffer, 0);
        if (got <= 0) {
            return received;
        }
        received.append(buffer, static_cast<std::size_t>(got));
    }
}

bool Connection::closed_within(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    char buffer[4096];
    while (std::chrono::steady_clock::now() < deadline) {
        pollfd wait{m_fd, POLLIN, 0};
        if (::poll(&wait, 1, 20) > 0 && ::recv(m_fd, buffer, sizeof buffer, 0) <= 0) {
            return true;
        }
    }
    return false;
}

WireResponse parse_response(const std::string& wire) {
    WireResponse response;
    const std::size_t end = wire.find("\r\n\r\n");
    if (wire.compare(0, 9, "HTTP/1.1 ") != 0 || end == std::string::npos) {
        throw std::runtime_error("not an HTTP/1.1 response: \"" + wire.substr(0, 80) + "\"");
    }
    response.status = std::stoi(wire.substr(9, 3));
    std::size_t line = wire.find("\r\n") + 2;
    while (line < end) {
        const std::size_t next = wire.find("\r\n", line);
        const std::string field = wire.substr(line, next - line);
        const std::size_t colon = field.find(':');
        std::string name = field.substr(0, colon);
        for (char& c : name) {
            c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        }
        std::size_t value = colon + 1;
        while (value < field.size() && field[value] == ' ') {
            ++value;
        }
        response.headers.emplace(name, field.substr(value));
        line = next + 2;
    }
    response.body = wire.substr(end + 4);
    return response;
}

WireResponse exchange(std::uint16_t port, std::string_view request) {
    Connection connection(port);
    connection.send(request);
    return parse_response(connection.read_until_closed());
}

std::string get_request(std::string_view target, const std::vector<std::string>& headers,
                        std::string_view method) {
    std::string request = std::string(method) + " " + std::string(target) +
                          " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n";
    for (const std::string& header : headers) {
        request += header + "\r\n";
    }
    return request + "\r\n";
}

}  // namespace pmc::test

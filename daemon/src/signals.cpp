#include "pmc/daemon/signals.hpp"

#include <pthread.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>

namespace pmc::daemon {

namespace {

sigset_t daemon_signals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGHUP);
    return set;
}

}  // namespace

void block_daemon_signals() {
    const sigset_t set = daemon_signals();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

Result<SignalReader> SignalReader::open() {
    const sigset_t set = daemon_signals();
    const int fd = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
    if (fd < 0) {
        return make_error(ErrorCode::io_error, std::string("signalfd: ") + std::strerror(errno));
    }
    return SignalReader(fd);
}

SignalReader::SignalReader(SignalReader&& other) noexcept : m_fd(other.m_fd) {
    other.m_fd = -1;
}

SignalReader::~SignalReader() {
    if (m_fd >= 0) {
        ::close(m_fd);
    }
}

std::vector<int> SignalReader::read_signals() {
    std::vector<int> signals;
    signalfd_siginfo info;
    while (::read(m_fd, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
        signals.push_back(static_cast<int>(info.ssi_signo));
    }
    return signals;
}

}  // namespace pmc::daemon

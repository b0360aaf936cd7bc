#pragma once
// The service manager's notification protocol (sd_notify(3)), without libsystemd: one datagram
// such as "READY=1" or "STOPPING=1" to the AF_UNIX socket named by $NOTIFY_SOCKET (a leading
// '@' names an abstract socket). Without $NOTIFY_SOCKET (not under systemd) it does nothing.

#include <string_view>

namespace pmc::daemon {

// Returns false when a socket was named but the datagram could not be sent; true otherwise.
bool notify_service_manager(std::string_view state);

}  // namespace pmc::daemon

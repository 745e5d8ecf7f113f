#include "ipc/tcp_connect.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

#include "ipc/tcp_listen.hpp"

namespace imud::ipc {

namespace {

// One address: 0 when connected, else the errno.
int try_connect(const addrinfo& a, int timeout_ms, int& fd_out) {
    const int fd = ::socket(a.ai_family, a.ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) return errno;
    int err = 0;
    if (::connect(fd, a.ai_addr, a.ai_addrlen) != 0) {
        err = errno;
        if (err == EINPROGRESS) {
            pollfd p{fd, POLLOUT, 0};
            const int n = ::poll(&p, 1, timeout_ms);
            socklen_t len = sizeof err;
            if (n <= 0)
                err = n == 0 ? ETIMEDOUT : errno;
            else if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0)
                err = errno;
        }
    }
    if (err != 0) {
        ::close(fd);
        return err;
    }
    fd_out = fd;
    return 0;
}

}  // namespace

int connect_tcp(const std::string& host_port, int timeout_ms) {
    const HostPort hp = parse_host_port(host_port);
    const std::string port = std::to_string(hp.port);
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_NUMERICSERV;
    addrinfo* res = nullptr;
    if (const int rc = ::getaddrinfo(hp.host.c_str(), port.c_str(), &hints, &res); rc != 0)
        throw std::system_error(EHOSTUNREACH, std::generic_category(),
                                "cannot resolve " + host_port + ": " + gai_strerror(rc));
    int err = ECONNREFUSED, fd = -1;
    for (const addrinfo* a = res; a && fd < 0; a = a->ai_next)
        err = try_connect(*a, timeout_ms, fd);
    ::freeaddrinfo(res);
    if (fd < 0) throw std::system_error(err, std::generic_category(), "connect to " + host_port);
    return fd;
}

}  // namespace imud::ipc

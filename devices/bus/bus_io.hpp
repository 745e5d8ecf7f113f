// What the i2c-dev and spidev glue share: an ioctl that retries on EINTR, and register numbers
// as "0x3b" in error messages.
#pragma once

#include <sys/ioctl.h>

#include <cerrno>
#include <cstdio>
#include <string>

namespace imud::bus {

inline int xioctl(int fd, unsigned long req, void* arg) {
    int r;
    do r = ::ioctl(fd, req, arg);
    while (r < 0 && errno == EINTR);
    return r;
}

}  // namespace imud::bus

// The floor of imud's fan-out design on this machine, measured the way
// ../shared/bench/fanout_limit.cpp does: one publisher writes a 300-byte line holding its send
// time to N non-blocking Unix stream sockets at the sample rate, one reader process epolls all N
// and records receive − send time. No device, estimator or JSON: only the kernel's socket and
// wake-up cost, which no daemon built on sockets can go below.
#pragma once

namespace imud::bench {

struct FloorResult {
    double p50_us = 0, p99_us = 0, p999_us = 0;
    double publisher_cpu_percent = 0;  ///< of one core, over the measured time
    long long lines = 0;               ///< received by the reader
};

/// Runs the floor for `seconds` (after a 0.5 s start) with `clients` sockets at `rate_hz`.
/// Throws std::runtime_error when a socket, fork or pipe fails.
FloorResult run_fanout_floor(int clients, double rate_hz, double seconds);

}  // namespace imud::bench

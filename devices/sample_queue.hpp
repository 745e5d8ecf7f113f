// The one bounded queue between every device thread and the estimator thread.
// Producers never block on a full queue: the oldest sample is dropped and counted per device.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <vector>

#include "devices/sample.hpp"

namespace imud {

class SampleQueue {
public:
    explicit SampleQueue(std::size_t capacity);

    /// Called from device threads. Never blocks beyond a short critical section.
    void push(const Sample& s);
    /// push() of `n` samples under one lock with at most one wake-up: a device that reads a
    /// FIFO (or the sim's batch) costs the estimator thread one wake per batch, not per sample.
    void push_many(const Sample* s, std::size_t n);

    /// For finite sources (replay at full speed) that must not lose data: waits up to `timeout`
    /// for a free slot instead of dropping. Returns false (sample not queued) on timeout or
    /// once close() was called.
    bool push_wait(const Sample& s, std::chrono::milliseconds timeout);

    /// Moves every queued sample into `out` (appended, oldest first), waiting up to `timeout`
    /// for the first. Returns the number moved; 0 on timeout. After close() it no longer waits:
    /// it hands out what is still queued, then returns 0.
    std::size_t pop_all(std::vector<Sample>& out, std::chrono::milliseconds timeout);

    /// Samples dropped for `device` since the last call (the count is reset by reading it).
    std::uint64_t take_dropped(std::uint32_t device);
    std::uint64_t total_dropped() const;

    /// Wakes a waiting consumer; later pops return immediately.
    void close();
    /// Makes the consumer's current (or next) pop_all return, with 0 samples if none are
    /// queued: news without a sample (a device's status changed) needs no polling.
    void wake_consumer();

    std::size_t capacity() const { return capacity_; }
    /// Samples currently queued.
    std::size_t size() const;
    bool closed() const;

private:
    mutable std::mutex mu_;
    std::condition_variable cv_;
    struct Free {
        void operator()(Sample* p) const { std::free(p); }
    };
    std::unique_ptr<Sample[], Free> ring_;
    std::size_t capacity_;
    std::size_t head_ = 0;  // index of the oldest sample
    std::size_t size_ = 0;
    std::vector<std::uint64_t> dropped_;  // indexed by device slot
    std::uint64_t total_dropped_ = 0;
    bool closed_ = false;
    bool woken_ = false;  // wake_consumer() since the last pop_all
    // Wake-ups are only sent when someone waits: at 8 kHz per device an unconditional
    // notify per sample would cost a futex syscall each.
    std::condition_variable space_cv_;  // push_wait() waiters
    unsigned consumers_waiting_ = 0;
    unsigned producers_waiting_ = 0;

    void push_locked(const Sample& s);
};

}  // namespace imud

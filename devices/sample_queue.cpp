// A fixed ring (allocated once) guarded by one mutex. Producers copy one sample in; the
// consumer moves everything out in at most two contiguous copies.
#include "devices/sample_queue.hpp"

#include <algorithm>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace imud {

static_assert(std::is_trivially_copyable_v<Sample> && std::is_trivially_destructible_v<Sample>,
              "the ring is calloc'd storage that samples are assigned into");

// calloc, not a vector: a vector value-initialises all of it (2.4 MB at the default 16384),
// while calloc'd pages stay untouched until a sample lands there. pop_all rewinds to the
// start, so only the largest backlog's pages are ever resident. Sample is trivially copyable
// (an implicit-lifetime type), so assigning into the zeroed storage is well defined.
SampleQueue::SampleQueue(std::size_t capacity)
    : ring_(static_cast<Sample*>(std::calloc(capacity, sizeof(Sample)))), capacity_(capacity) {
    if (capacity == 0) throw std::invalid_argument("SampleQueue: capacity must be at least 1");
    if (!ring_) throw std::bad_alloc();
}

void SampleQueue::push_locked(const Sample& s) {
    if (size_ == capacity_) {
        // Full: the oldest sample goes, and it is charged to the device that lost it.
        const std::uint32_t victim = ring_[head_].device;
        if (victim >= dropped_.size()) dropped_.resize(std::size_t{victim} + 1, 0);
        ++dropped_[victim];
        ++total_dropped_;
        head_ = head_ + 1 == capacity_ ? 0 : head_ + 1;
        --size_;
    }
    std::size_t tail = head_ + size_;
    if (tail >= capacity_) tail -= capacity_;
    ring_[tail] = s;
    ++size_;
}

void SampleQueue::push(const Sample& s) {
    bool wake = false;
    {
        std::lock_guard lock(mu_);
        push_locked(s);
        wake = consumers_waiting_ > 0;
    }
    if (wake) cv_.notify_one();
}

void SampleQueue::push_many(const Sample* s, std::size_t n) {
    if (n == 0) return;
    bool wake = false;
    {
        std::lock_guard lock(mu_);
        for (std::size_t i = 0; i < n; ++i) push_locked(s[i]);
        wake = consumers_waiting_ > 0;
    }
    if (wake) cv_.notify_one();
}

bool SampleQueue::push_wait(const Sample& s, std::chrono::milliseconds timeout) {
    bool wake = false;
    {
        std::unique_lock lock(mu_);
        if (size_ == capacity_ && !closed_) {
            ++producers_waiting_;
            space_cv_.wait_for(lock, timeout, [&] { return size_ < capacity_ || closed_; });
            --producers_waiting_;
        }
        if (closed_ || size_ == capacity_) return false;
        push_locked(s);
        wake = consumers_waiting_ > 0;
    }
    if (wake) cv_.notify_one();
    return true;
}

std::size_t SampleQueue::pop_all(std::vector<Sample>& out, std::chrono::milliseconds timeout) {
    bool wake_producers = false;
    std::size_t n = 0;
    {
        std::unique_lock lock(mu_);
        if (size_ == 0 && !closed_ && !woken_) {
            ++consumers_waiting_;
            cv_.wait_for(lock, timeout, [&] { return size_ > 0 || closed_ || woken_; });
            --consumers_waiting_;
        }
        woken_ = false;
        n = size_;
        if (n == 0) return 0;
        const std::size_t first = std::min(n, capacity_ - head_);
        out.insert(out.end(), ring_.get() + head_, ring_.get() + head_ + first);
        out.insert(out.end(), ring_.get(), ring_.get() + (n - first));
        head_ = 0;
        size_ = 0;
        wake_producers = producers_waiting_ > 0;
    }
    if (wake_producers) space_cv_.notify_all();
    return n;
}

std::uint64_t SampleQueue::take_dropped(std::uint32_t device) {
    std::lock_guard lock(mu_);
    if (device >= dropped_.size()) return 0;
    return std::exchange(dropped_[device], 0);
}

std::uint64_t SampleQueue::total_dropped() const {
    std::lock_guard lock(mu_);
    return total_dropped_;
}

std::size_t SampleQueue::size() const {
    std::lock_guard lock(mu_);
    return size_;
}

bool SampleQueue::closed() const {
    std::lock_guard lock(mu_);
    return closed_;
}

void SampleQueue::wake_consumer() {
    {
        std::lock_guard lock(mu_);
        woken_ = true;
    }
    cv_.notify_one();
}

void SampleQueue::close() {
    {
        std::lock_guard lock(mu_);
        closed_ = true;
    }
    cv_.notify_all();
    space_cv_.notify_all();
}

}  // namespace imud

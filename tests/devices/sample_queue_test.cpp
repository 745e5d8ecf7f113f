#include "devices/sample_queue.hpp"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace imud {
namespace {

using namespace std::chrono_literals;

Sample make(std::uint32_t device, std::uint64_t seq) {
    Sample s;
    s.device = device;
    s.seq = seq;
    s.t_ns = static_cast<std::int64_t>(seq);
    return s;
}

TEST(SampleQueue, PopAllReturnsSamplesInOrder) {
    SampleQueue q(8);
    for (std::uint64_t i = 0; i < 5; ++i) q.push(make(0, i));
    EXPECT_EQ(q.size(), 5u);
    std::vector<Sample> out{make(9, 99)};  // pop_all appends
    ASSERT_EQ(q.pop_all(out, 0ms), 5u);
    ASSERT_EQ(out.size(), 6u);
    for (std::uint64_t i = 0; i < 5; ++i) EXPECT_EQ(out[i + 1].seq, i);
    EXPECT_EQ(q.size(), 0u);
    EXPECT_EQ(q.pop_all(out, 1ms), 0u);
}

TEST(SampleQueue, PushManyQueuesInOrderAndDropsTheOldestWhenFull) {
    SampleQueue q(8);
    std::vector<Sample> burst;
    for (std::uint64_t i = 0; i < 11; ++i) burst.push_back(make(2, i));
    q.push_many(burst.data(), 5);
    q.push_many(burst.data(), 0);  // nothing, no wake-up
    EXPECT_EQ(q.size(), 5u);
    q.push_many(burst.data() + 5, 6);  // 11 in a queue of 8: the 3 oldest go
    std::vector<Sample> out;
    ASSERT_EQ(q.pop_all(out, 0ms), 8u);
    for (std::uint64_t i = 0; i < 8; ++i) EXPECT_EQ(out[i].seq, i + 3);
    EXPECT_EQ(q.take_dropped(2), 3u);
}

TEST(SampleQueue, WakeConsumerEndsAWaitWithoutSamples) {
    SampleQueue q(8);
    std::vector<Sample> out;
    std::atomic<bool> returned{false};
    std::thread consumer([&] {
        q.pop_all(out, 30s);
        returned = true;
    });
    q.wake_consumer();  // before or during its wait: either way the pop returns
    consumer.join();
    EXPECT_TRUE(returned);
    EXPECT_TRUE(out.empty());
    // The wake is used up: the next pop waits (here: times out) again.
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(q.pop_all(out, 50ms), 0u);
    EXPECT_GE(std::chrono::steady_clock::now() - t0, 50ms);
}

TEST(SampleQueue, WrapsAroundTheRing) {
    SampleQueue q(4);
    std::vector<Sample> out;
    std::uint64_t seq = 0;
    for (int round = 0; round < 5; ++round) {
        for (int i = 0; i < 3; ++i) q.push(make(0, seq++));
        out.clear();
        ASSERT_EQ(q.pop_all(out, 0ms), 3u);
        for (int i = 0; i < 3; ++i)
            EXPECT_EQ(out[static_cast<std::size_t>(i)].seq,
                      seq - 3 + static_cast<std::uint64_t>(i));
    }
    EXPECT_EQ(q.total_dropped(), 0u);
}

TEST(SampleQueue, OverflowDropsTheOldestAndCountsPerDevice) {
    SampleQueue q(4);
    // Device 0 fills the queue, then device 2 pushes 3 more: three of device 0's go.
    for (std::uint64_t i = 0; i < 4; ++i) q.push(make(0, i));
    for (std::uint64_t i = 0; i < 3; ++i) q.push(make(2, i));
    EXPECT_EQ(q.size(), 4u);
    EXPECT_EQ(q.total_dropped(), 3u);
    EXPECT_EQ(q.take_dropped(0), 3u);
    EXPECT_EQ(q.take_dropped(0), 0u);  // reset by reading
    EXPECT_EQ(q.take_dropped(2), 0u);
    EXPECT_EQ(q.take_dropped(7), 0u);  // never seen
    std::vector<Sample> out;
    ASSERT_EQ(q.pop_all(out, 0ms), 4u);
    EXPECT_EQ(out[0].device, 0u);
    EXPECT_EQ(out[0].seq, 3u);  // the newest of device 0 survived
    for (std::size_t i = 1; i < 4; ++i) {
        EXPECT_EQ(out[i].device, 2u);
        EXPECT_EQ(out[i].seq, i - 1);
    }
    EXPECT_EQ(q.total_dropped(), 3u);  // the total is not reset
}

TEST(SampleQueue, PushWaitDoesNotDropWithASlowConsumer) {
    SampleQueue q(3);
    constexpr std::uint64_t kN = 20000;
    std::thread producer([&] {
        for (std::uint64_t i = 0; i < kN; ++i) ASSERT_TRUE(q.push_wait(make(1, i), 5000ms));
    });
    std::vector<Sample> got;
    while (got.size() < kN) {
        if (q.pop_all(got, 5000ms) == 0) break;
    }
    producer.join();
    ASSERT_EQ(got.size(), kN);
    for (std::uint64_t i = 0; i < kN; ++i) ASSERT_EQ(got[i].seq, i);
    EXPECT_EQ(q.total_dropped(), 0u);
}

TEST(SampleQueue, PushWaitTimesOutOnAFullQueue) {
    SampleQueue q(1);
    EXPECT_TRUE(q.push_wait(make(0, 0), 0ms));
    EXPECT_FALSE(q.push_wait(make(0, 1), 5ms));
    EXPECT_EQ(q.size(), 1u);
    EXPECT_EQ(q.total_dropped(), 0u);
}

TEST(SampleQueue, CloseWakesConsumerAndWaitingProducer) {
    SampleQueue q(1);
    q.push(make(0, 0));
    std::atomic<bool> producer_result{true};
    std::thread producer([&] { producer_result = q.push_wait(make(0, 1), 60000ms); });
    SampleQueue empty(4);
    std::atomic<std::size_t> consumer_result{99};
    std::thread consumer([&] {
        std::vector<Sample> out;
        consumer_result = empty.pop_all(out, 60000ms);
    });
    // Both threads would block for a minute; close() must release them at once. The pause only
    // makes it likely that they block first (nothing shows it): a close() before they wait must
    // release them just as well, so the test holds in either order.
    std::this_thread::sleep_for(20ms);
    q.close();
    empty.close();
    producer.join();
    consumer.join();
    EXPECT_FALSE(producer_result);
    EXPECT_EQ(consumer_result, 0u);
    EXPECT_TRUE(q.closed());
    // What was queued before close() is still handed out, without waiting.
    std::vector<Sample> out;
    EXPECT_EQ(q.pop_all(out, 60000ms), 1u);
    EXPECT_EQ(q.pop_all(out, 60000ms), 0u);
}

TEST(SampleQueue, SeveralProducersLoseNothingWhenBigEnough) {
    SampleQueue q(1 << 16);
    constexpr int kProducers = 4;
    constexpr std::uint64_t kEach = 10000;
    std::vector<std::thread> ts;
    for (int d = 0; d < kProducers; ++d)
        ts.emplace_back([&q, d] {
            for (std::uint64_t i = 0; i < kEach; ++i)
                q.push(make(static_cast<std::uint32_t>(d), i));
        });
    for (auto& t : ts) t.join();
    std::vector<Sample> out;
    q.pop_all(out, 0ms);
    ASSERT_EQ(out.size(), kProducers * kEach);
    std::vector<std::uint64_t> next(kProducers, 0);
    for (const auto& s : out) ASSERT_EQ(s.seq, next[s.device]++);  // per-device order kept
}

TEST(SampleQueue, ZeroCapacityIsRejected) { EXPECT_THROW(SampleQueue(0), std::invalid_argument); }

}  // namespace
}  // namespace imud

// Server basics over real sockets: greeting, WATCH, streaming, fan-out, overflow.
#include <atomic>
#include <set>
#include <thread>

#include "ipc/watch.hpp"
#include "tests/ipc/test_support.hpp"

namespace imud::ipc::test {
namespace {

using ServerTest = ServerFixture;

// The streaming tests run with publish() writing itself, the server thread writing, and mixed.
struct ServerWriteMode : ServerFixture, ::testing::WithParamInterface<std::size_t> {
    ServerOptions options() {
        ServerOptions opt;
        opt.direct_writes = GetParam();
        return opt;
    }
};
INSTANTIATE_TEST_SUITE_P(DirectAndQueued, ServerWriteMode,
                         ::testing::Values(std::size_t{1000}, std::size_t{8}, std::size_t{0}),
                         [](const auto& p) { return "direct_writes_" + std::to_string(p.param); });

TEST_F(ServerTest, SendsVersionOnConnect) {
    start();
    Client c(path);
    auto v = c.read(3000ms);
    ASSERT_TRUE(v);
    EXPECT_EQ(v->at("class"), "VERSION");
    EXPECT_EQ(v->at("proto_major"), kProtoMajor);
    EXPECT_EQ(v->at("proto_minor"), kProtoMinor);
    EXPECT_EQ(v->at("release"), std::string(release()));
    EXPECT_EQ(c.request("?VERSION;", "VERSION").at("rev"), std::string(revision()));
    EXPECT_TRUE(eventually([&] { return server->client_count() == 1; }));
}

TEST_F(ServerTest, WatchRepliesWithTheSpecInForceAndDevices) {
    start();
    auto c = connect();
    c->send(R"(?WATCH={"enable":true,"raw":true,"rate":10};)");
    auto w = c->read(3000ms);
    ASSERT_TRUE(w);
    EXPECT_EQ(w->at("class"), "WATCH");
    EXPECT_EQ(w->at("enable"), true);
    EXPECT_EQ(w->at("raw"), true);
    EXPECT_EQ(w->at("corrected"), true) << "defaults filled in";
    EXPECT_EQ(w->at("rate"), 10.0);
    auto d = c->read(3000ms);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->at("class"), "DEVICES");
    EXPECT_EQ(d->at("devices").size(), 2u);
    // A bare ?WATCH; reports without changing anything.
    const auto again = c->request("?WATCH;", "WATCH");
    EXPECT_EQ(again.at("raw"), true);
    EXPECT_EQ(again.at("rate"), 10.0);
    EXPECT_EQ(counter("watching"), 1u);
    c->request(R"(?WATCH={"enable":false})", "WATCH");
    EXPECT_EQ(counter("watching"), 0u);
}

TEST_F(ServerTest, WatchErrorsKeepTheConnection) {
    start();
    auto c = connect();
    EXPECT_THROW(c->request(R"(?WATCH={"device":"nope","enable":true})", "WATCH"), Refused);
    EXPECT_THROW(c->request(R"(?WATCH={"rate":"10"})", "WATCH"), Refused);
    EXPECT_EQ(counter("watching"), 0u) << "a rejected WATCH changes nothing";
    EXPECT_EQ(c->request(R"(?WATCH={"device":"imu1","enable":true})", "WATCH").at("device"),
              "imu1");
}

TEST_P(ServerWriteMode, PublishReachesAWatchingClientInOrder) {
    start(options());
    auto c = watcher(R"({"enable":true,"raw":true,"bias":true})");
    for (std::uint64_t seq = 0; seq < 20; ++seq) server->publish(sample("imu0", seq), 1000);
    for (std::uint64_t seq = 0; seq < 20; ++seq) {
        for (const char* want : {"IMU:raw", "IMU:corrected", "ATT", "BIAS"}) {
            auto j = c->read(3000ms);
            ASSERT_TRUE(j) << "seq " << seq << " " << want;
            std::string got = j->at("class");
            if (got == "IMU") got += ":" + j->at("kind").get<std::string>();
            EXPECT_EQ(got, want);
            EXPECT_EQ(j->at("seq").get<std::uint64_t>(), seq);
            EXPECT_EQ(j->at("device"), "imu0");
        }
    }
    EXPECT_FALSE(c->read(50ms).has_value());
    EXPECT_EQ(counter("lines_sent"), 80u);
}

// A FIFO's burst of samples: every line arrives in order, and each client is written once for
// the whole batch (issue 14: one send per sample per client was most of the fan-out's cost).
TEST_P(ServerWriteMode, ABatchIsWrittenOncePerClient) {
    start(options());
    const char* raw_only = R"({"enable":true,"raw":true,"corrected":false,"attitude":false})";
    auto a = watcher(raw_only);
    auto b = watcher(raw_only);
    a->request("?VERSION;", "VERSION");  // the server is idle: no reply left to write
    b->request("?VERSION;", "VERSION");
    const auto sends0 = counter("sends");
    server->begin_batch();
    for (std::uint64_t seq = 0; seq < 10; ++seq) server->publish(sample("imu0", seq), 1000);
    EXPECT_FALSE(a->read(50ms).has_value()) << "written before the batch ended";
    server->end_batch();
    for (Client* c : {a.get(), b.get()}) {
        for (std::uint64_t seq = 0; seq < 10; ++seq) {
            auto j = c->read(3000ms);
            ASSERT_TRUE(j) << "seq " << seq;
            EXPECT_EQ(j->at("seq").get<std::uint64_t>(), seq);
        }
    }
    EXPECT_EQ(counter("sends") - sends0, 2u) << "one send per client for 10 samples";
    EXPECT_EQ(counter("lines_sent"), 20u);
}

// WATCH batch_ms: the lines wait for the client's window, then go in one send.
TEST_F(ServerTest, ABatchMsClientGetsItsLinesTogetherAfterItsWindow) {
    start();
    auto c =
        watcher(R"({"enable":true,"raw":true,"corrected":false,"attitude":false,"batch_ms":300})");
    c->request("?VERSION;", "VERSION");
    const auto sends0 = counter("sends");
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t seq = 0; seq < 20; ++seq) server->publish(sample("imu0", seq), 1000);
    EXPECT_FALSE(c->read(100ms).has_value()) << "sent before its 300 ms window";
    for (std::uint64_t seq = 0; seq < 20; ++seq) {
        auto j = c->read(3000ms);
        ASSERT_TRUE(j) << "seq " << seq;
        EXPECT_EQ(j->at("seq").get<std::uint64_t>(), seq);
    }
    EXPECT_GE(std::chrono::steady_clock::now() - t0, 300ms);
    EXPECT_EQ(counter("sends") - sends0, 1u) << "20 samples, one send";
    // A request is answered at once, with what was held before it.
    server->publish(sample("imu0", 20), 1000);
    EXPECT_EQ(c->request("?VERSION;", "VERSION").at("class"), "VERSION");
}

TEST_F(ServerTest, WatchBatchMsIsCheckedAndEchoed) {
    start();
    auto c = connect();
    EXPECT_THROW(c->request(R"(?WATCH={"batch_ms":-1})", "WATCH"), Refused);
    EXPECT_THROW(c->request(R"(?WATCH={"batch_ms":5000})", "WATCH"), Refused);
    EXPECT_THROW(c->request(R"(?WATCH={"batch_ms":"10"})", "WATCH"), Refused);
    EXPECT_EQ(c->request(R"(?WATCH={"batch_ms":10})", "WATCH").at("batch_ms"), 10.0);
    EXPECT_FALSE(c->request(R"(?WATCH={"batch_ms":0})", "WATCH").contains("batch_ms"));
}

TEST_F(ServerTest, NobodyWatchingMeansNothingEncoded) {
    start();
    auto idle = connect();  // connected but not watching
    for (std::uint64_t seq = 0; seq < 100; ++seq) server->publish(sample("imu0", seq), 1000);
    EXPECT_EQ(counter("lines_encoded"), 0u);
    EXPECT_EQ(counter("samples_published"), 0u);
    EXPECT_FALSE(idle->read(50ms).has_value());
}

TEST_F(ServerTest, DeviceFilterAndDecimation) {
    start();
    auto only1 = watcher(R"({"enable":true,"device":"imu1","attitude":false})");
    auto slow = watcher(R"({"enable":true,"rate":100,"corrected":false})");
    for (std::uint64_t seq = 0; seq < 50; ++seq) {
        server->publish(sample("imu0", seq), 1000);
        server->publish(sample("imu1", seq), 100);
    }
    int from1 = 0;
    while (auto j = only1->read(200ms)) {
        EXPECT_EQ(j->at("device"), "imu1");
        EXPECT_EQ(j->at("class"), "IMU");
        ++from1;
    }
    EXPECT_EQ(from1, 50);
    std::set<std::uint64_t> imu0_seqs;
    int imu1_count = 0;
    while (auto j = slow->read(200ms)) {
        EXPECT_EQ(j->at("class"), "ATT");
        if (j->at("device") == "imu0")
            imu0_seqs.insert(j->at("seq").get<std::uint64_t>());
        else
            ++imu1_count;
    }
    EXPECT_EQ(imu0_seqs, (std::set<std::uint64_t>{0, 10, 20, 30, 40})) << "1000 Hz → 100 Hz";
    EXPECT_EQ(imu1_count, 50) << "100 Hz device not decimated at rate 100";
}

TEST_F(ServerTest, EachStreamIsEncodedOncePerSample) {
    start();
    std::vector<std::unique_ptr<Client>> clients;
    for (int i = 0; i < 5; ++i) clients.push_back(watcher());
    for (std::uint64_t seq = 0; seq < 10; ++seq) server->publish(sample("imu0", seq), 1000);
    EXPECT_EQ(counter("lines_encoded"), 20u) << "corrected + ATT per sample, shared by 5 clients";
    EXPECT_EQ(counter("lines_sent"), 100u);
}

TEST_P(ServerWriteMode, FiftyClientsAllReceiveEverything) {
    start(options());
    constexpr int kClients = 50;
    constexpr std::uint64_t kSamples = 500;
    std::vector<std::unique_ptr<Client>> clients;
    for (int i = 0; i < kClients; ++i)
        clients.push_back(watcher(R"({"enable":true,"attitude":false})"));
    std::vector<std::uint64_t> next(kClients, 0);
    std::vector<bool> ok(kClients, true);
    std::thread publisher([&] {
        for (std::uint64_t seq = 0; seq < kSamples; ++seq) {
            server->publish(sample("imu0", seq), 1000);
            std::this_thread::sleep_for(200us);  // a 5 kHz device: the pace is the test input
        }
    });
    std::vector<std::thread> readers;
    for (int i = 0; i < kClients; ++i) {
        readers.emplace_back([&, i] {
            while (next[i] < kSamples) {
                auto j = clients[i]->read(3000ms);
                if (!j || j->at("class") != "IMU" || j->at("seq").get<std::uint64_t>() != next[i]) {
                    ok[i] = false;
                    return;
                }
                ++next[i];
            }
        });
    }
    publisher.join();
    for (auto& t : readers) t.join();
    for (int i = 0; i < kClients; ++i) {
        EXPECT_TRUE(ok[i]) << "client " << i << " stopped at seq " << next[i];
        EXPECT_EQ(next[i], kSamples);
    }
    EXPECT_EQ(counter("dropped"), 0u);
}

TEST_P(ServerWriteMode, ANonReadingClientGetsOverflowAndOthersLoseNothing) {
    ServerOptions opt = options();
    opt.client_buffer_bytes = 16 * 1024;
    start(opt);
    auto lazy = watcher();
    auto busy = watcher();
    constexpr std::uint64_t kSamples = 4000;  // ~1.4 MB per client: far beyond buffer + kernel
    std::atomic<std::uint64_t> busy_next{0};
    std::atomic<bool> busy_ok{true};
    std::thread reader([&] {
        while (busy_next < kSamples) {
            auto j = busy->read(5000ms);
            if (!j) {
                busy_ok = false;
                return;
            }
            if (j->at("class") == "ATT") continue;
            if (j->at("class") != "IMU" || j->at("seq").get<std::uint64_t>() != busy_next) {
                busy_ok = false;
                return;
            }
            ++busy_next;
        }
    });
    for (std::uint64_t seq = 0; seq < kSamples; ++seq) {
        // Flow control for the busy reader only (at most 32 samples ahead, far below its
        // buffers), so it cannot overflow however slow the machine is; the lazy one never reads.
        while (busy_ok && busy_next + 32 < seq) std::this_thread::sleep_for(20us);
        server->publish(sample("imu0", seq), 1000);
    }
    reader.join();
    EXPECT_TRUE(busy_ok) << "the reading client stopped at " << busy_next;
    EXPECT_EQ(busy_next.load(), kSamples);
    ASSERT_GT(counter("dropped"), 0u) << "the lazy client never overflowed";

    // Now the lazy client reads: whole samples up to the overflow, then OVERFLOW with the count.
    std::set<std::uint64_t> got;
    std::uint64_t lost = 0;
    int overflows = 0;
    while (auto j = lazy->read(300ms)) {
        const std::string cls = j->at("class");
        if (cls == "OVERFLOW") {
            EXPECT_EQ(j->at("device"), "imu0");
            lost += j->at("lost").get<std::uint64_t>();
            ++overflows;
        } else if (cls == "IMU") {
            got.insert(j->at("seq").get<std::uint64_t>());
        }
    }
    EXPECT_GE(overflows, 1);
    EXPECT_GT(lost, 0u);
    EXPECT_EQ(got.size() + lost, kSamples) << "every sample is either delivered or counted";
    EXPECT_EQ(lost, counter("dropped"));

    // After draining, it receives new samples again.
    server->publish(sample("imu0", kSamples), 1000);
    auto j = read_class(*lazy, "IMU");
    EXPECT_EQ(j.at("seq").get<std::uint64_t>(), kSamples);
}

TEST_F(ServerTest, BroadcastReachesWatchingClientsOnly) {
    start();
    auto w = watcher();
    auto idle = connect();
    server->broadcast(R"({"class":"DEVICE","path":"imu2","event":"add"})"
                      "\n");
    EXPECT_EQ(read_class(*w, "DEVICE").at("path"), "imu2");
    EXPECT_FALSE(idle->read(100ms).has_value());
}

TEST_F(ServerTest, OtherRequestsGoToTheHandler) {
    start();
    auto c = connect();
    const auto r = c->request(R"(?GET={"device":"imu0"};)", "GET");
    EXPECT_EQ(r.at("args").at("device"), "imu0");
    EXPECT_EQ(c->request("?DEVICES;", "DEVICES").at("ok"), true);
    EXPECT_EQ(c->request("?POLL;", "POLL").at("ok"), true);
    EXPECT_EQ(c->request("?BIAS;", "BIAS").at("ok"), true);
    EXPECT_EQ(handler.handled_copy(), (std::vector<std::string>{"GET", "DEVICES", "POLL", "BIAS"}));
}

TEST_F(ServerTest, AHandlerExceptionIsAnErrorNotACrash) {
    start();
    auto c = connect();
    try {
        c->request(R"(?GET={"boom":true};)", "GET");
        FAIL() << "no ERROR";
    } catch (const Refused& e) {
        EXPECT_NE(std::string(e.what()).find("internal error in ?GET: boom"), std::string::npos);
    }
    EXPECT_EQ(c->request("?VERSION;", "VERSION").at("class"), "VERSION");
}

TEST_F(ServerTest, DisconnectsAreNoticed) {
    start();
    {
        auto a = watcher();
        auto b = connect();
        EXPECT_TRUE(eventually([&] { return server->client_count() == 2; }));
        EXPECT_EQ(counter("watching"), 1u);
    }
    EXPECT_TRUE(eventually([&] { return server->client_count() == 0; }));
    EXPECT_EQ(counter("watching"), 0u);
    for (std::uint64_t seq = 0; seq < 10; ++seq) server->publish(sample("imu0", seq), 1000);
    EXPECT_EQ(counter("lines_encoded"), 0u);
}

}  // namespace
}  // namespace imud::ipc::test

#include "devices/replay/replay_device.hpp"

#include <sys/stat.h>

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "devices/log_csv.hpp"
#include "devices/registry.hpp"
#include "test_util.hpp"

namespace imud {
namespace {

using namespace std::chrono_literals;
using test::mono_now_ns;

const std::string kHeader =
    "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,"
    "mag_z_uT,temp_c\n";

// Row i: t = t0 + i·dt, values derived from i so every row is distinguishable.
std::string rows(int n, double dt = 0.01, double t0 = 5.0) {
    std::ostringstream o;
    o.precision(17);
    for (int i = 0; i < n; ++i)
        o << t0 + i * dt << ',' << 0.001 * i << ',' << -0.002 * i << ",0.5," << 0.1 * i
          << ",0,9.81," << (i % 2 ? "nan,nan,nan," : "20,-5,-40,") << 25 + 0.01 * i << '\n';
    return o.str();
}

std::vector<Sample> drain_until_end(ReplayDevice& dev, SampleQueue& q, test::StatusLog& log) {
    std::vector<Sample> out;
    const auto deadline =
        std::chrono::steady_clock::now() + 60s;  // a hang guard, not a timing check
    while (!log.wait_for(DeviceState::ended, 0s) && !log.wait_for(DeviceState::failed, 0s) &&
           std::chrono::steady_clock::now() < deadline)
        q.pop_all(out, 20ms);
    q.pop_all(out, 0ms);
    dev.stop();
    return out;
}

std::unique_ptr<ReplayDevice> make(const std::string& uri) {
    return std::make_unique<ReplayDevice>(ReplayConfig::from_uri(DeviceUri::parse(uri)), uri);
}

TEST(Replay, DeliversTheRowsInOrderWithTheirValues) {
    test::TempDir dir;
    const auto path = dir.write("log.csv", kHeader + rows(6));
    auto dev = make("replay:" + path + "?speed=max");
    SampleQueue q(64);
    test::StatusLog log;
    const std::int64_t before = mono_now_ns();
    dev->start({&q, 2, log.callback()});
    EXPECT_TRUE(dev->info().has_mag);
    EXPECT_NEAR(dev->info().rate_hz, 100, 1e-6);
    const auto got = drain_until_end(*dev, q, log);
    ASSERT_EQ(got.size(), 6u);
    for (std::size_t i = 0; i < got.size(); ++i) {
        const double k = static_cast<double>(i);
        EXPECT_EQ(got[i].device, 2u);
        EXPECT_EQ(got[i].seq, i);
        EXPECT_DOUBLE_EQ(got[i].gyr[0], 0.001 * k);
        EXPECT_DOUBLE_EQ(got[i].gyr[1], -0.002 * k);
        EXPECT_DOUBLE_EQ(got[i].acc[0], 0.1 * k);
        EXPECT_DOUBLE_EQ(got[i].acc[2], 9.81);
        EXPECT_EQ(got[i].has(kHasMag), i % 2 == 0);
        if (i % 2 == 0) {
            EXPECT_DOUBLE_EQ(got[i].mag[2], -40);
        }
        EXPECT_NEAR(got[i].temp_c, 25 + 0.01 * k, 1e-12);
        EXPECT_GE(got[i].t_ns, before);
        // max speed keeps the log's own spacing.
        if (i > 0) {
            EXPECT_NEAR(static_cast<double>(got[i].t_ns - got[i - 1].t_ns), 1e7, 2);
        }
    }
    const auto seen = log.copy();
    ASSERT_FALSE(seen.empty());
    EXPECT_EQ(seen.front().state, DeviceState::running);
    EXPECT_EQ(seen.back().state, DeviceState::ended);
    EXPECT_EQ(dev->status().state, DeviceState::ended);
    EXPECT_EQ(dev->stats().at("samples"), 6u);
    EXPECT_EQ(dev->stats().at("lines_bad"), 0u);
}

TEST(Replay, PacedReplayMapsLogTimeOntoClockMonotonic) {
    test::TempDir dir;
    const auto path = dir.write("log.csv", kHeader + rows(30, 0.01));  // 0.29 s of log
    auto dev = make("replay:" + path + "?speed=10");
    SampleQueue q(64);
    test::StatusLog log;
    const std::int64_t before = mono_now_ns();
    dev->start({&q, 0, log.callback()});
    const auto got = drain_until_end(*dev, q, log);
    const std::int64_t after = mono_now_ns();
    ASSERT_EQ(got.size(), 30u);
    for (std::size_t i = 0; i < got.size(); ++i) {
        EXPECT_GE(got[i].t_ns, before);
        EXPECT_LE(got[i].t_ns, after);  // delivered when due, not ahead of time
        if (i > 0) {
            EXPECT_NEAR(static_cast<double>(got[i].t_ns - got[i - 1].t_ns), 1e6, 2);  // 10 ms / 10
        }
    }
}

TEST(Replay, MaxSpeedLosesNothingIntoASmallQueue) {
    test::TempDir dir;
    constexpr int kN = 20000;
    const auto path = dir.write("big.csv", kHeader + rows(kN, 0.001));
    auto dev = make("replay:" + path + "?speed=max");
    SampleQueue q(4);
    test::StatusLog log;
    dev->start({&q, 1, log.callback()});
    std::vector<Sample> got;
    while (got.size() < kN && q.pop_all(got, 10000ms) > 0) {
    }
    EXPECT_TRUE(log.wait_for(DeviceState::ended));
    dev->stop();
    ASSERT_EQ(got.size(), static_cast<std::size_t>(kN));
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i].seq, i);
    EXPECT_EQ(q.total_dropped(), 0u);
}

TEST(Replay, MalformedLineIsCountedReportedAndSkipped) {
    test::TempDir dir;
    std::string text = kHeader + rows(3);
    text += "5.03,abc,0,0,0,0,9.81,1,2,3,25\n";  // not a number
    text += "5.04,1,2\n";                        // too few fields
    text += "4.00,0,0,0,0,0,9.81,1,2,3,25\n";    // time goes backwards
    text += rows(2, 0.01, 5.05);
    const auto path = dir.write("bad.csv", text);
    auto dev = make("replay:" + path + "?speed=max");
    SampleQueue q(64);
    test::StatusLog log;
    dev->start({&q, 0, log.callback()});
    const auto got = drain_until_end(*dev, q, log);
    ASSERT_EQ(got.size(), 5u);
    EXPECT_NEAR(static_cast<double>(got[3].t_ns - got[2].t_ns), 3e7,
                2);  // the gap of the skipped rows
    EXPECT_EQ(dev->stats().at("lines_bad"), 3u);
    EXPECT_EQ(dev->status().state, DeviceState::ended);
    int reports = 0;
    for (const auto& s : log.copy())
        for (const char* line : {":5:", ":6:", ":7:"})
            reports += s.message.find(path + line) != std::string::npos;
    EXPECT_EQ(reports, 3);
}

TEST(Replay, MalformedFirstRowsAreReportedToo) {
    test::TempDir dir;
    const auto path = dir.write("badstart.csv", kHeader + "x,1,2,3,4,5,6,7,8,9,10\n" + rows(3));
    auto dev = make("replay:" + path + "?speed=max");
    SampleQueue q(64);
    test::StatusLog log;
    dev->start({&q, 0, log.callback()});
    const auto got = drain_until_end(*dev, q, log);
    EXPECT_EQ(got.size(), 3u);
    EXPECT_EQ(dev->stats().at("lines_bad"), 1u);
    bool reported = false;
    for (const auto& s : log.copy())
        reported = reported || s.message.find(path + ":2:") != std::string::npos;
    EXPECT_TRUE(reported);
}

TEST(Replay, MissingFileFailsAtStartWithPathAndReason) {
    test::TempDir dir;
    const std::string path = (dir.path / "nope.csv").string();
    auto dev = make("replay:" + path);  // building does not open
    SampleQueue q(4);
    try {
        dev->start({&q, 0, {}});
        FAIL() << "no error";
    } catch (const DeviceError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(path), std::string::npos) << m;
        EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
    }
    EXPECT_THROW(make("replay:" + dir.path.string())->start({&q, 0, {}}),
                 DeviceError);  // a directory
    const auto header_only = dir.write("empty.csv", kHeader);
    EXPECT_THROW(make("replay:" + header_only)->start({&q, 0, {}}), DeviceError);
    const auto not_a_log = dir.write("other.csv", "a,b\n1,2\n");
    EXPECT_THROW(make("replay:" + not_a_log)->start({&q, 0, {}}), DeviceError);
}

// /dev/zero never ends and a FIFO blocks the open until a writer comes: both wedged an ?ADD.
TEST(Replay, NonRegularFilesAreRefusedAtOnce) {
    test::TempDir dir;
    const std::string fifo = (dir.path / "log.fifo").string();
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    SampleQueue q(4);
    for (const std::string& path : {std::string("/dev/zero"), fifo}) {
        try {
            make("replay:" + path)->start({&q, 0, {}});
            FAIL() << path << ": no error";
        } catch (const DeviceError& e) {
            EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos)
                << e.what();
        }
    }
}

// A capture folder: one device's files, played in name order as one stream; a file from after a
// reboot (its times start lower) follows one period later; a torn last line is skipped.
TEST(Replay, ACaptureFolderPlaysItsFilesInNameOrderAsOneStream) {
    test::TempDir dir;
    dir.write("sim0-20261221T100000-0000.csv", kHeader + rows(4, 0.01, 50.0));
    dir.write("sim0-20261221T100001-0001.csv", kHeader + rows(3, 0.01, 50.04) + "50.07,0.1,");
    dir.write("sim0-20261221T110000-0002.csv", kHeader + rows(2, 0.01, 3.0));  // after a reboot
    dir.write("notes.txt", "not a log");
    auto dev = make("replay:" + dir.path.string() + "?speed=max");
    SampleQueue q(64);
    test::StatusLog log;
    dev->start({&q, 0, log.callback()});
    const auto got = drain_until_end(*dev, q, log);
    ASSERT_EQ(got.size(), 9u);
    for (std::size_t i = 1; i < got.size(); ++i) {
        EXPECT_EQ(got[i].seq, i);
        EXPECT_NEAR(static_cast<double>(got[i].t_ns - got[i - 1].t_ns), 1e7, 2) << i;
    }
    EXPECT_DOUBLE_EQ(got[4].gyr[0], 0.0);  // the second file's first row
    EXPECT_DOUBLE_EQ(got[8].gyr[0], 0.001);
    EXPECT_EQ(dev->stats().at("lines_bad"), 1u);  // the torn line
    bool reported = false;
    for (const auto& st : log.copy())
        reported = reported || st.message.find("torn last line") != std::string::npos;
    EXPECT_TRUE(reported);
    EXPECT_EQ(dev->status().state, DeviceState::ended);
}

TEST(Replay, AFolderWithoutLogsIsRefused) {
    test::TempDir dir;
    dir.write("notes.txt", "x");
    SampleQueue q(4);
    try {
        make("replay:" + dir.path.string())->start({&q, 0, {}});
        FAIL() << "no error";
    } catch (const DeviceError& e) {
        EXPECT_NE(std::string(e.what()).find("holds no .csv"), std::string::npos) << e.what();
    }
}

// Rows that are all rejected used to read "no data rows after the header".
TEST(Replay, AllRowsRejectedSaysSo) {
    test::TempDir dir;
    const auto path = dir.write(
        "huge_t.csv", kHeader + "1e300,0,0,0,0,0,9.8,1,2,3,20\n1e300,0,0,0,0,0,9.8,1,2,3,20\n");
    SampleQueue q(4);
    try {
        make("replay:" + path)->start({&q, 0, {}});
        FAIL() << "no error";
    } catch (const DeviceError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("no valid data rows"), std::string::npos) << m;
        EXPECT_NE(m.find("2 rejected"), std::string::npos) << m;
        EXPECT_NE(m.find("time stamp must be a finite number"), std::string::npos) << m;
    }
}

TEST(Replay, LoopContinuesSeqAndTime) {
    test::TempDir dir;
    const auto path = dir.write("loop.csv", kHeader + rows(3, 0.01));
    auto dev = make("replay:" + path + "?speed=max&loop=1");
    SampleQueue q(8);
    dev->start({&q, 0, {}});
    std::vector<Sample> got;
    while (got.size() < 12 && q.pop_all(got, 10000ms) > 0) {
    }
    dev->stop();
    ASSERT_GE(got.size(), 12u);
    for (std::size_t i = 1; i < 12; ++i) {
        EXPECT_EQ(got[i].seq, i);
        EXPECT_NEAR(static_cast<double>(got[i].t_ns - got[i - 1].t_ns), 1e7, 2)
            << i;  // even across the seam
        EXPECT_DOUBLE_EQ(got[i].gyr[0], 0.001 * static_cast<double>(i % 3));
    }
    EXPECT_GE(dev->stats().at("loops"), 3u);
    EXPECT_EQ(dev->status().state, DeviceState::stopped);
}

TEST(Replay, UriKeys) {
    const auto c = ReplayConfig::from_uri(DeviceUri::parse("replay:rel/log.csv?speed=max&loop=1"));
    EXPECT_TRUE(c.max_speed());
    EXPECT_TRUE(c.loop);
    EXPECT_TRUE(std::filesystem::path(c.path).is_absolute());
    EXPECT_DOUBLE_EQ(ReplayConfig::from_uri(DeviceUri::parse("replay:/a.csv?speed=2.5")).speed,
                     2.5);
    EXPECT_THROW(ReplayConfig::from_uri(DeviceUri::parse("replay:/a.csv?speed=0")), UriError);
    EXPECT_THROW(ReplayConfig::from_uri(DeviceUri::parse("replay:/a.csv?speed=fast")), UriError);
    EXPECT_THROW(ReplayConfig::from_uri(DeviceUri::parse("replay:/a.csv?sped=2")), UriError);
    auto dev = make_device("replay:/tmp/x.csv");
    EXPECT_EQ(dev->info().driver, "replay");
    EXPECT_EQ(dev->info().stable_id, "replay-/tmp/x.csv");
    EXPECT_EQ(dev->info().path, "/tmp/x.csv");
}

TEST(Replay, RealRecordingAtMaxSpeedMatchesOfflineReading) {
    const auto path = test::data_dir() / "fusion_example" / "sensor_data.csv";
    ASSERT_TRUE(std::filesystem::exists(path))
        << "recorded data not found at " << path << " (set IMUD_DATA_DIR)";
    std::vector<Sample> offline;
    {
        std::ifstream in(path);
        ImuLogReader r(in, path.string());
        Sample s;
        while (r.next(s)) offline.push_back(s);
    }
    ASSERT_GT(offline.size(), 1000u);
    auto dev = make("replay:" + path.string() + "?speed=max");
    SampleQueue q(256);
    test::StatusLog log;
    dev->start({&q, 0, log.callback()});
    const auto got = drain_until_end(*dev, q, log);
    ASSERT_EQ(got.size(), offline.size());
    const std::int64_t shift = got[0].t_ns - offline[0].t_ns;
    for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i].t_ns - shift, offline[i].t_ns) << i;
        ASSERT_EQ(got[i].gyr, offline[i].gyr) << i;
        ASSERT_EQ(got[i].acc, offline[i].acc) << i;
        ASSERT_EQ(got[i].valid, offline[i].valid) << i;
    }
    EXPECT_EQ(dev->stats().at("lines_bad"), 0u);
}

}  // namespace
}  // namespace imud

namespace imud {
namespace {

TEST(Replay, AFileOfGarbageAfterSomeRowsFails) {
    test::TempDir dir;
    std::string text = kHeader + rows(3);
    for (std::uint64_t i = 0; i < ReplayDevice::kMaxConsecutiveBad; ++i) text += "garbage\n";
    text += rows(1, 0.01, 9.0);
    const auto path = dir.write("garbage.csv", text);
    auto dev = make("replay:" + path + "?speed=max");
    SampleQueue q(64);
    test::StatusLog log;
    dev->start({&q, 0, log.callback()});
    const auto got = drain_until_end(*dev, q, log);
    EXPECT_EQ(got.size(), 3u);
    EXPECT_EQ(dev->status().state, DeviceState::failed);
    EXPECT_NE(dev->status().message.find("giving up"), std::string::npos) << dev->status().message;
    EXPECT_EQ(dev->stats().at("lines_bad"), ReplayDevice::kMaxConsecutiveBad);
    // Only the first malformed lines are reported one by one.
    std::uint64_t reports = 0;
    for (const auto& s : log.copy())
        reports += s.message.find("skipped malformed line") != std::string::npos;
    EXPECT_EQ(reports, ReplayDevice::kReportedBadLines);
}

}  // namespace
}  // namespace imud

// The flight recorder's pieces: the rotating files (size limit, oldest removed, names in time
// order, whole rows only, recovery after a failure), the queue and its writer thread (drops
// counted when full, never blocking the caller) and the [capture] table.
#include "daemon/capture.hpp"

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/capture_files.hpp"
#include "daemon/config.hpp"
#include "daemon/device_json.hpp"
#include "devices/log_csv.hpp"
#include "devices/log_file.hpp"

namespace imud {
namespace {

namespace fs = std::filesystem;

struct TempDir {
    fs::path path;
    TempDir() {
        char tmpl[] = "/tmp/imud-capture-XXXXXX";
        path = ::mkdtemp(tmpl);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

std::vector<CaptureRecord> records(std::uint64_t first, std::size_t n) {
    std::vector<CaptureRecord> out;
    for (std::size_t i = 0; i < n; ++i) {
        CaptureRecord r;
        r.sample.seq = first + i;
        r.sample.t_ns = 1'000'000'000 + static_cast<std::int64_t>(first + i) * 1'000'000;
        r.sample.gyr = {0.001 * static_cast<double>(i), 0.002, -0.003};
        r.sample.acc = {0.1, -0.2, 9.81};
        r.sample.valid = kHasGyr | kHasAcc;
        r.realtime_ns = 1'798'000'000'000'000'000 + r.sample.t_ns;
        out.push_back(r);
    }
    return out;
}

std::vector<std::string> files_in(const fs::path& folder) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(folder)) out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

// Every seq of the files, read back with the log reader (as replay: does) from the seq column.
std::vector<std::uint64_t> seqs_in(const std::vector<std::string>& files) {
    std::vector<std::uint64_t> out;
    for (const auto& f : files) {
        auto in = open_log_file(f);  // plain or .gz
        CsvReader r(*in, f);
        const std::size_t col = *r.column("seq");
        std::vector<bool> wanted(r.columns().size(), false);
        wanted[col] = true;
        r.parse_only(wanted);
        std::vector<double> row;
        while (r.next(row)) out.push_back(static_cast<std::uint64_t>(row[col]));
        EXPECT_EQ(r.torn_last_line(), "") << f;
    }
    return out;
}

TEST(CaptureFiles, RotatesBySizeKeepsMaxFilesAndNamesSortInOrder) {
    TempDir tmp;
    CaptureFiles files(tmp.path.string(), "sim0", 2048, 3);
    std::string error;
    std::uint64_t seq = 0;
    for (int batch = 0; batch < 20; ++batch) {
        auto r = records(seq, 7);
        ASSERT_EQ(files.write(r, error), r.size()) << error;
        seq += r.size();
    }
    const auto names = files_in(tmp.path / "sim0");
    ASSERT_EQ(names.size(), 3u);
    EXPECT_GT(files.files_opened(), 3u);
    for (const auto& n : names) {
        EXPECT_LE(fs::file_size(n), 2048u) << n;
        EXPECT_EQ(fs::path(n).filename().string().rfind("sim0-", 0), 0u) << n;
    }
    EXPECT_EQ(names.back(), files.file());
    files.close();
    const auto seqs = seqs_in(names);
    ASSERT_FALSE(seqs.empty());
    EXPECT_EQ(seqs.back(), seq - 1);  // the newest kept, continuous back to the oldest kept
    for (std::size_t i = 1; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], seqs[i - 1] + 1);
    EXPECT_EQ(files.records(), seq);
}

TEST(CaptureFiles, GzipCompressesEachFullFileOnceClosedAndKeepsTheOpenOnePlain) {
    TempDir tmp;
    CaptureFiles files(tmp.path.string(), "sim0", 4096, 0, true);
    std::string error;
    ASSERT_EQ(files.write(records(0, 200), error), 200u) << error;
    const auto names = files_in(tmp.path / "sim0");
    ASSERT_GE(names.size(), 3u);
    for (std::size_t i = 0; i + 1 < names.size(); ++i)
        EXPECT_TRUE(names[i].ends_with(".csv.gz")) << names[i];
    EXPECT_TRUE(names.back().ends_with(".csv")) << names.back();  // open: plain, crash-proof
    EXPECT_EQ(files.take_compress_error(), "");
    files.close();
    std::vector<std::uint64_t> want(200);
    for (std::size_t i = 0; i < want.size(); ++i) want[i] = i;
    EXPECT_EQ(seqs_in(names), want);
    EXPECT_LT(fs::file_size(names[0]), 4096u / 2);
}

TEST(CaptureFiles, FilesReadBackAsTheImuLog) {
    TempDir tmp;
    std::string error;
    const auto r = records(0, 50);
    {
        CaptureFiles files(tmp.path.string(), "a/b#2", 1 << 20, 0);
        ASSERT_EQ(files.write(r, error), r.size());
    }
    const auto names = files_in(tmp.path / "a_b_2");  // a safe folder name
    ASSERT_EQ(names.size(), 1u);
    std::ifstream in(names[0]);
    ImuLogReader reader(in, names[0]);
    Sample s;
    std::size_t n = 0;
    while (reader.next(s)) {
        EXPECT_EQ(s.t_ns, r[n].sample.t_ns);
        EXPECT_EQ(s.gyr, r[n].sample.gyr);
        EXPECT_FALSE(s.has(kHasMag));
        ++n;
    }
    EXPECT_EQ(n, r.size());
}

TEST(CaptureFiles, GoesOnAfterTheFilesAlreadyThereAndSkipsWhatSitsAtItsName) {
    TempDir tmp;
    std::string error;
    {
        CaptureFiles files(tmp.path.string(), "dev", 1 << 20, 0);
        ASSERT_EQ(files.write(records(0, 3), error), 3u);
    }
    CaptureFiles again(tmp.path.string(), "dev", 1 << 20, 0);
    ASSERT_EQ(again.write(records(3, 3), error), 3u);
    const auto names = files_in(tmp.path / "dev");
    ASSERT_EQ(names.size(), 2u);
    EXPECT_NE(names[1].find("-0001.csv"), std::string::npos) << names[1];
    EXPECT_EQ(names[1], again.file());
}

TEST(CaptureFiles, AFifoAmongTheFilesIsNeverOpened) {
    TempDir tmp;
    fs::create_directories(tmp.path / "dev");
    const std::string fifo = (tmp.path / "dev" / "dev-20260101T000000-0000.csv").string();
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    CaptureFiles files(tmp.path.string(), "dev", 1 << 20, 0);
    std::string error;
    ASSERT_EQ(files.write(records(0, 3), error), 3u) << error;  // (would block on the FIFO)
    EXPECT_NE(files.file().find("-0001.csv"), std::string::npos) << files.file();
    EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST(CaptureFiles, AFailureIsReportedAndTheNextWriteRecovers) {
    TempDir tmp;
    const fs::path folder = tmp.path / "dev";
    // Something that is not a folder where the device's folder goes: every open fails.
    std::ofstream(folder.string()) << "in the way";
    CaptureFiles files(tmp.path.string(), "dev", 1 << 20, 0);
    std::string error;
    EXPECT_EQ(files.write(records(0, 5), error), 0u);
    EXPECT_NE(error.find(folder.string()), std::string::npos) << error;
    fs::remove(folder);
    error.clear();
    EXPECT_EQ(files.write(records(5, 5), error), 5u) << error;
    EXPECT_EQ(seqs_in(files_in(folder)), (std::vector<std::uint64_t>{5, 6, 7, 8, 9}));
}

// (in the child) 100 rows into a file that may not grow past 3000 bytes: exits 0 when the
// write failed and said so.
[[noreturn]] void write_past_the_size_limit(const std::string& dir) {
    ::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
    rlimit lim{3000, 3000};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    CaptureFiles files(dir, "dev", 1 << 20, 0);
    std::string error;
    const std::size_t n = files.write(records(0, 100), error);
    std::_Exit(n == 0 && error.find("cannot write") != std::string::npos ? 0 : 1);
}

// A disk that fills in the middle of a write(2): the part of a row that got in is cut off again,
// so the file holds whole rows only. RLIMIT_FSIZE makes the short write (in a child process, as
// the limit covers every file the process writes).
TEST(CaptureFiles, AWriteThatFillsTheDiskLeavesOnlyWholeRows) {
    TempDir tmp;
    const std::string dir = tmp.path.string();
    EXPECT_EXIT(write_past_the_size_limit(dir), ::testing::ExitedWithCode(0), "");
    const auto names = files_in(tmp.path / "dev");
    ASSERT_EQ(names.size(), 1u);
    std::ifstream in(names[0]);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.back(), '\n');  // the header alone: the batch did not fit, none of it stays
    EXPECT_LT(text.size(), 3000u);
    EXPECT_TRUE(seqs_in(names).empty());
}

TEST(Capture, RecordNeverBlocksAndCountsWhatAFullQueueDrops) {
    TempDir tmp;
    Capture capture(64);
    CaptureConfig cfg;
    cfg.dir = tmp.path.string();
    capture.start(cfg);
    // Far more than the queue holds, as fast as possible: some are dropped, none is lost
    // silently, and every one written is whole and in order.
    const auto r = records(0, 20000);
    for (const auto& x : r) capture.record("sim0", x.sample, x.realtime_ns);
    capture.stop();
    const auto st = capture.stats().at("sim0");
    EXPECT_EQ(st.records + st.dropped, r.size());
    EXPECT_EQ(st.state, "stopped");
    const auto seqs = seqs_in(files_in(tmp.path / "sim0"));
    EXPECT_EQ(seqs.size(), st.records);
    EXPECT_TRUE(std::is_sorted(seqs.begin(), seqs.end()));
}

TEST(Capture, OnlyTheNamedDevicesAndDevicesShowTheState) {
    TempDir tmp;
    Capture capture;
    CaptureConfig cfg;
    cfg.dir = tmp.path.string();
    cfg.devices = {"a"};
    capture.start(cfg);
    const auto r = records(0, 10);
    for (const auto& x : r) {
        capture.record("a", x.sample, x.realtime_ns);
        capture.record("b", x.sample, x.realtime_ns);
    }
    DeviceView a, b;
    a.name = "a";
    b.name = "b";
    capture.describe(a);
    capture.describe(b);
    EXPECT_EQ(a.capture, "writing");
    EXPECT_EQ(b.capture, "");
    capture.stop();
    EXPECT_EQ(capture.stats().count("b"), 0u);
    EXPECT_EQ(capture.stats().at("a").records, 10u);
    EXPECT_FALSE(fs::exists(tmp.path / "b"));
}

TEST(Capture, StartRefusesAFolderItCannotCreate) {
    TempDir tmp;
    std::ofstream((tmp.path / "file").string()) << "x";
    Capture capture;
    CaptureConfig cfg;
    cfg.dir = (tmp.path / "file" / "sub").string();
    EXPECT_THROW(capture.start(cfg), std::runtime_error);
    EXPECT_FALSE(capture.running());
}

TEST(CaptureConfig, ParsesTheTableAndNamesBadValues) {
    Config c = parse_config(
        "[capture]\ndir = \"/var/lib/imud/capture\"\nmax_bytes = 1048576\nmax_files = 5\n"
        "devices = [\"sim0\", \"imu\"]\ncompress = \"gzip\"\n",
        "imud.conf");
    EXPECT_EQ(c.capture.dir, "/var/lib/imud/capture");
    EXPECT_EQ(c.capture.max_bytes, 1048576u);
    EXPECT_EQ(c.capture.max_files, 5u);
    EXPECT_EQ(c.capture.devices, (std::vector<std::string>{"sim0", "imu"}));
    EXPECT_TRUE(c.capture.gzip);
    EXPECT_FALSE(parse_config("", "imud.conf").capture.enabled());
    auto capture_error_of = [](const std::string& text) {
        try {
            parse_config(text, "imud.conf");
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(
        capture_error_of("[capture]\ndir = \"x\"\n").rfind("imud.conf:2:7: key 'capture.dir'", 0),
        0u);
    EXPECT_NE(capture_error_of("[capture]\ndir = \"/x\"\nmax_bytes = 1\n").find("imud.conf:3:13"),
              std::string::npos);
    EXPECT_NE(capture_error_of("[capture]\ndir = \"/x\"\ndevices = [1]\n").find("capture.devices"),
              std::string::npos);
    EXPECT_NE(capture_error_of("[capture]\nmax_files = 2\n").find("dir"), std::string::npos);
}

}  // namespace
}  // namespace imud

// CsvReader, ImuLogReader and ImuLogWriter: the happy paths, every malformed input the brief
// lists (each must be a LogError naming file:line:col), a writer->reader round trip and the
// real recorded files.
#include "devices/log_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/offline/offline_test_util.hpp"

namespace imud {
namespace {

using offline_test::data_file;

// Runs `f`, which must throw LogError whose message starts with "<where>: " and contains `what`.
void expect_log_error(const std::function<void()>& f, const std::string& where,
                      const std::string& what) {
    try {
        f();
    } catch (const LogError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(where + ": ", 0), 0u)
            << "message: " << msg << "\nexpected at " << where;
        EXPECT_NE(msg.find(what), std::string::npos)
            << "message: " << msg << "\nexpected: " << what;
        return;
    }
    ADD_FAILURE() << "no LogError thrown; expected " << where << ": " << what;
}

// Reads every row of `text` with a CsvReader (to provoke errors in data rows).
std::size_t read_all_csv(const std::string& text, const std::string& name = "f.csv") {
    std::istringstream in(text);
    CsvReader r(in, name);
    std::vector<double> row;
    std::size_t n = 0;
    while (r.next(row)) ++n;
    return n;
}

std::vector<Sample> read_all_imu(const std::string& text, const std::string& name = "f.csv") {
    std::istringstream in(text);
    ImuLogReader r(in, name);
    std::vector<Sample> out;
    Sample s;
    while (r.next(s)) out.push_back(s);
    return out;
}

const std::string kImudHeader =
    "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,"
    "mag_x_uT,mag_y_uT,mag_z_uT";

// ---------------------------------------------------------------------------------------------
// CsvReader: accepted input

TEST(CsvReader, ParsesHeaderAndNumbers) {
    std::istringstream in("a,b,c\n1,-2.5,3e-3\n+4, 5 ,6\n");
    CsvReader r(in, "x.csv");
    ASSERT_EQ(r.columns().size(), 3u);
    EXPECT_EQ(r.columns()[1], "b");
    EXPECT_EQ(r.column("c"), 2u);
    EXPECT_FALSE(r.column("d").has_value());
    std::vector<double> row;
    ASSERT_TRUE(r.next(row));
    EXPECT_EQ(r.line(), 2u);
    EXPECT_DOUBLE_EQ(row[0], 1.0);
    EXPECT_DOUBLE_EQ(row[1], -2.5);
    EXPECT_DOUBLE_EQ(row[2], 3e-3);
    ASSERT_TRUE(r.next(row));
    EXPECT_DOUBLE_EQ(row[0], 4.0);
    EXPECT_DOUBLE_EQ(row[1], 5.0);
    EXPECT_FALSE(r.next(row));
    EXPECT_FALSE(r.next(row));  // stays at EOF
}

TEST(CsvReader, NanSpellingsAndEmptyFieldsAreNan) {
    std::istringstream in("a,b,c,d\nnan,NaN,,1\n");
    CsvReader r(in, "x.csv");
    std::vector<double> row;
    ASSERT_TRUE(r.next(row));
    EXPECT_TRUE(std::isnan(row[0]));
    EXPECT_TRUE(std::isnan(row[1]));
    EXPECT_TRUE(std::isnan(row[2]));
    EXPECT_EQ(row[3], 1.0);
}

TEST(CsvReader, AcceptsCrlfBomBlankLinesAndNoFinalNewline) {
    std::istringstream in("\xEF\xBB\xBFx,y\r\n1,2\r\n\r\n3,4");
    CsvReader r(in, "x.csv");
    EXPECT_EQ(r.columns()[0], "x");
    EXPECT_EQ(r.columns()[1], "y");  // no '\r' left in the last name
    std::vector<double> row;
    ASSERT_TRUE(r.next(row));
    EXPECT_EQ(row[1], 2.0);
    ASSERT_TRUE(r.next(row));
    EXPECT_EQ(row[0], 3.0);
    EXPECT_EQ(row[1], 4.0);
    EXPECT_EQ(r.line(), 4u);  // blank line 3 was counted, then skipped
    EXPECT_FALSE(r.next(row));
}

TEST(CsvReader, LinesSpanningManyReadChunksAreWhole) {
    // A long (but allowed) line crosses the internal 64 KiB chunks.
    std::string header, data;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        header += i ? ",c" : "c";  // appends: GCC 12 -Wrestrict misfires on "lit" + string
        header += std::to_string(i);
        if (i) data += ',';
        data += std::to_string(i);
        data += ".5";
    }
    std::istringstream in(header + "\n" + data + "\n" + data + "\n");
    CsvReader r(in, "wide.csv");
    std::vector<double> row;
    for (int k = 0; k < 2; ++k) {
        ASSERT_TRUE(r.next(row));
        ASSERT_EQ(row.size(), static_cast<std::size_t>(n));
        EXPECT_EQ(row[12345], 12345.5);
        EXPECT_EQ(row[n - 1], n - 1 + 0.5);
    }
    EXPECT_FALSE(r.next(row));
}

TEST(CsvReader, ParseOnlySkipsUnwantedColumnsButStillCountsThem) {
    std::istringstream in("a,b,c\n1,junk,3\n1,2\n");
    CsvReader r(in, "x.csv");
    r.parse_only({true, false, true});
    std::vector<double> row;
    ASSERT_TRUE(r.next(row));
    EXPECT_EQ(row[0], 1.0);
    EXPECT_TRUE(std::isnan(row[1]));
    EXPECT_EQ(row[2], 3.0);
    expect_log_error([&] { r.next(row); }, "x.csv:3:4", "too few fields");
}

TEST(CsvReader, NumbersAreBitIdenticalToFromChars) {
    // The reader has a fast path for plain decimals; it must never differ from from_chars.
    std::mt19937_64 rng(3);
    std::string text = "v\n";
    std::vector<std::string> fields;
    for (int i = 0; i < 20000; ++i) {
        std::string f = (rng() & 1) ? "-" : "";
        const int int_digits = static_cast<int>(rng() % 12);
        const int dec_digits = static_cast<int>(rng() % 24);
        for (int k = 0; k < int_digits; ++k) f += static_cast<char>('0' + rng() % 10);
        if (int_digits == 0) f += '0';
        if (dec_digits > 0) f += '.';
        for (int k = 0; k < dec_digits; ++k) f += static_cast<char>('0' + rng() % 10);
        if (i % 7 == 0) {
            f += 'e';
            f += std::to_string(static_cast<int>(rng() % 40) - 20);
        }
        fields.push_back(f);
        text += f + "\n";
    }
    std::istringstream in(text);
    CsvReader r(in, "n.csv");
    std::vector<double> row;
    for (const auto& f : fields) {
        ASSERT_TRUE(r.next(row));
        double expect = 0;
        std::from_chars(f.data(), f.data() + f.size(), expect);
        ASSERT_EQ(std::memcmp(&row[0], &expect, sizeof expect), 0) << f;
    }
}

// ---------------------------------------------------------------------------------------------
// CsvReader: every malformed case is a LogError at file:line:col

TEST(CsvReaderErrors, EmptyFile) {
    expect_log_error([] { read_all_csv(""); }, "f.csv:1:1", "empty file");
}

TEST(CsvReaderErrors, EmptyHeaderRow) {
    expect_log_error([] { read_all_csv("\n1,2\n"); }, "f.csv:1:1", "empty header row");
}

TEST(CsvReaderErrors, EmptyColumnName) {
    const std::string h = "a,,c";
    expect_log_error([&] { read_all_csv(h + "\n1,2,3\n"); },
                     "f.csv:1:" + std::to_string(h.find(",,") + 2), "empty column name (column 2)");
}

TEST(CsvReaderErrors, DuplicateColumn) {
    const std::string h = "t,x,y,x";
    expect_log_error([&] { read_all_csv(h + "\n"); }, "f.csv:1:" + std::to_string(h.rfind('x') + 1),
                     "duplicate column 'x'");
}

TEST(CsvReaderErrors, TooFewFields) {
    const std::string bad = "4,5";
    expect_log_error([&] { read_all_csv("a,b,c\n1,2,3\n" + bad + "\n"); },
                     "f.csv:3:" + std::to_string(bad.size() + 1), "expected 3, found 2");
}

TEST(CsvReaderErrors, TooManyFields) {
    const std::string bad = "1,2,3,4,5";
    expect_log_error([&] { read_all_csv("a,b,c\n" + bad + "\n"); },
                     "f.csv:2:" + std::to_string(bad.find('4') + 1), "expected 3, found 5");
}

TEST(CsvReaderErrors, NotANumberNamesFieldAndColumn) {
    const std::string bad = "1, 2x ,3";
    expect_log_error([&] { read_all_csv("a,bee,c\n" + bad + "\n"); },
                     "f.csv:2:" + std::to_string(bad.find("2x") + 1),
                     "not a number: '2x' in column 'bee'");
}

TEST(CsvReaderErrors, NumberOutOfRange) {
    expect_log_error([] { read_all_csv("a\n1e999\n"); }, "f.csv:2:1", "out of range");
}

TEST(CsvReaderErrors, TenMegabyteLine) {
    const std::string huge(10u << 20, '7');
    expect_log_error([&] { read_all_csv("a,b\n1,2\n" + huge + "\n"); },
                     "f.csv:3:" + std::to_string(CsvReader::kMaxLineBytes + 1), "line longer than");
    // Also as the header, and without any newline at all.
    expect_log_error([&] { read_all_csv(huge); },
                     "f.csv:1:" + std::to_string(CsvReader::kMaxLineBytes + 1), "line longer than");
}

TEST(CsvReaderErrors, BinaryGarbageIsAnErrorNotACrash) {
    std::string garbage;
    std::mt19937 rng(42);
    for (int i = 0; i < 5000; ++i) garbage += static_cast<char>(rng() & 0xff);
    try {
        read_all_csv("a,b\n" + garbage);
        ADD_FAILURE() << "garbage accepted";
    } catch (const LogError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("f.csv:", 0), 0u);
    }
}

// ---------------------------------------------------------------------------------------------
// ImuLogReader

TEST(ImuLogReader, ReadsImudFormatInAnyOrderIgnoringOtherColumns) {
    const std::string text =
        "extra,acc_z_m_s2,acc_y_m_s2,acc_x_m_s2,t_s,gyr_z_rad_s,gyr_y_rad_s,gyr_x_rad_s,temp_c\n"
        "not-a-number,9.8,0.2,0.1,0.5,0.03,0.02,0.01,25.5\n"
        ",9.7,0.2,0.1,0.51,0.03,0.02,0.01,\n";
    std::istringstream in(text);
    ImuLogReader r(in, "o.csv");
    EXPECT_EQ(r.format(), "imud");
    EXPECT_FALSE(r.has_mag_columns());
    EXPECT_TRUE(r.has_temp_column());
    Sample s;
    ASSERT_TRUE(r.next(s));
    EXPECT_EQ(s.seq, 0u);
    EXPECT_EQ(s.t_ns, 500000000);
    EXPECT_EQ(s.gyr[0], 0.01);
    EXPECT_EQ(s.gyr[2], 0.03);
    EXPECT_EQ(s.acc[0], 0.1);
    EXPECT_EQ(s.acc[2], 9.8);
    EXPECT_EQ(s.temp_c, 25.5);
    EXPECT_TRUE(s.has(kHasGyr));
    EXPECT_TRUE(s.has(kHasAcc));
    EXPECT_FALSE(s.has(kHasMag));
    EXPECT_TRUE(s.has(kHasTemp));
    ASSERT_TRUE(r.next(s));
    EXPECT_EQ(s.seq, 1u);
    EXPECT_EQ(s.t_ns, 510000000);
    EXPECT_FALSE(s.has(kHasTemp));  // empty temp field
    EXPECT_FALSE(r.next(s));
}

TEST(ImuLogReader, MissingMagValuesClearTheMagBit) {
    const auto v =
        read_all_imu(kImudHeader + "\n0,0,0,0,0,0,9.8,1,2,3\n0.01,0,0,0,0,0,9.8,nan,nan,nan\n");
    ASSERT_EQ(v.size(), 2u);
    EXPECT_TRUE(v[0].has(kHasMag));
    EXPECT_EQ(v[0].mag[1], 2.0);
    EXPECT_FALSE(v[1].has(kHasMag));
    EXPECT_TRUE(v[1].has(kHasGyr));
}

TEST(ImuLogReader, TimeStampsRoundToNanoseconds) {
    const auto v = read_all_imu(kImudHeader +
                                "\n0.0035,0,0,0,0,0,0,0,0,0\n1234.000000001,0,0,0,0,0,0,0,0,0\n");
    ASSERT_EQ(v.size(), 2u);
    EXPECT_EQ(v[0].t_ns, 3500000);
    EXPECT_EQ(v[1].t_ns, 1234000000001);
}

TEST(ImuLogReader, FusionHeaderIsDetectedAndConvertedToSi) {
    const std::string text =
        "Time (s),Gyroscope X (deg/s),Gyroscope Y (deg/s),Gyroscope Z (deg/s),"
        "Accelerometer X (g),Accelerometer Y (g),Accelerometer Z (g),"
        "Magnetometer X (uT),Magnetometer Y (uT),Magnetometer Z (uT)\n"
        "0.25,180,-90,1,0,0.5,1,15.3,0.4,-41\n";
    std::istringstream in(text);
    ImuLogReader r(in, "fusion.csv");
    EXPECT_EQ(r.format(), "fusion");
    EXPECT_TRUE(r.has_mag_columns());
    Sample s;
    ASSERT_TRUE(r.next(s));
    EXPECT_EQ(s.t_ns, 250000000);
    EXPECT_NEAR(s.gyr[0], std::numbers::pi, 1e-15);
    EXPECT_NEAR(s.gyr[1], -std::numbers::pi / 2, 1e-15);
    EXPECT_NEAR(s.gyr[2], std::numbers::pi / 180, 1e-15);
    EXPECT_NEAR(s.acc[1], 0.5 * 9.80665, 1e-12);
    EXPECT_NEAR(s.acc[2], 9.80665, 1e-12);
    EXPECT_EQ(s.mag[0], 15.3);  // already µT
    EXPECT_EQ(s.mag[2], -41.0);
    EXPECT_TRUE(s.has(kHasMag));
}

TEST(ImuLogReaderErrors, HeaderOnly) {
    expect_log_error([] { read_all_imu(kImudHeader + "\n"); }, "f.csv:2:1", "no data rows");
}

TEST(ImuLogReaderErrors, EmptyFile) {
    expect_log_error([] { read_all_imu(""); }, "f.csv:1:1", "empty file");
}

TEST(ImuLogReaderErrors, MissingRequiredColumnsAreAllNamed) {
    expect_log_error(
        [] { read_all_imu("t_s,gyr_x_rad_s,gyr_y_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n"); },
        "f.csv:1:1", "missing required column(s): gyr_z_rad_s");
    expect_log_error([] { read_all_imu("t_s,acc_x_m_s2\n"); }, "f.csv:1:1",
                     "gyr_x_rad_s, gyr_y_rad_s, gyr_z_rad_s");
}

TEST(ImuLogReaderErrors, PartialMagnetometerColumns) {
    expect_log_error(
        [] {
            read_all_imu(
                "t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,"
                "acc_z_m_s2,mag_x_uT,mag_z_uT\n");
        },
        "f.csv:1:1", "missing: mag_y_uT");
}

TEST(ImuLogReaderErrors, DuplicateColumn) {
    const std::string h = kImudHeader + ",gyr_x_rad_s";
    expect_log_error([&] { read_all_imu(h + "\n"); },
                     "f.csv:1:" + std::to_string(h.rfind("gyr_x") + 1),
                     "duplicate column 'gyr_x_rad_s'");
}

TEST(ImuLogReaderErrors, UnknownFormatAndMissingHeader) {
    expect_log_error([] { read_all_imu("time,gx\n1,2\n"); }, "f.csv:1:1", "unknown log format");
    expect_log_error([] { read_all_imu("0.1,0.2,0.3\n"); }, "f.csv:1:1", "header row is required");
}

TEST(ImuLogReaderErrors, TimeGoingBackwards) {
    const std::string bad = "0.005,0,0,0,0,0,9.8,0,0,0";
    expect_log_error(
        [&] {
            read_all_imu(kImudHeader + "\n0,0,0,0,0,0,9.8,0,0,0\n0.01,0,0,0,0,0,9.8,0,0,0\n" + bad +
                         "\n");
        },
        "f.csv:4:1", "time goes backwards: 0.005 s after 0.01 s");
}

TEST(ImuLogReaderErrors, TimeStampNotFinite) {
    const std::string h =
        "gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2";
    const std::string bad = "0,0,0,nan,0,0,0";
    expect_log_error([&] { read_all_imu(h + "\n" + bad + "\n"); },
                     "f.csv:2:" + std::to_string(bad.find("nan") + 1),
                     "time stamp must be a finite");
}

TEST(ImuLogReaderErrors, BadNumberInAUsedColumn) {
    const std::string bad = "0,0,0,zz,0,0,9.8,0,0,0";
    expect_log_error([&] { read_all_imu(kImudHeader + "\n" + bad + "\n"); },
                     "f.csv:2:" + std::to_string(bad.find("zz") + 1), "in column 'gyr_z_rad_s'");
}

TEST(ImuLogReaderErrors, WrongFieldCount) {
    const std::string bad = "0,0,0,0,0,0,9.8,0,0";
    expect_log_error([&] { read_all_imu(kImudHeader + "\n" + bad + "\n"); },
                     "f.csv:2:" + std::to_string(bad.size() + 1), "expected 10, found 9");
}

// ---------------------------------------------------------------------------------------------
// Writer -> reader round trip

TEST(ImuLogWriter, RoundTripIsExact) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> nd(0.0, 3.0);
    std::uniform_int_distribution<int> gap(1, 5000000);
    std::vector<Sample> in;
    std::int64_t t = -1500000000;  // negative stamps too
    for (int i = 0; i < 2000; ++i) {
        Sample s;
        s.seq = static_cast<std::uint64_t>(i);
        s.t_ns = t;
        t += gap(rng);
        for (int a = 0; a < 3; ++a) {
            s.gyr[a] = nd(rng);
            s.acc[a] = nd(rng) * 1e3;
            s.mag[a] = nd(rng) * 1e-7;
        }
        s.temp_c = 20 + nd(rng);
        s.valid = kHasGyr | kHasAcc;
        if (i % 3 != 0) s.valid |= kHasMag;
        if (i % 5 != 0) s.valid |= kHasTemp;
        in.push_back(s);
    }
    for (bool with_temp : {true, false}) {
        std::ostringstream out;
        {
            ImuLogWriter w(out, with_temp);
            for (const auto& s : in) w.write(s);
        }
        std::istringstream back(out.str());
        ImuLogReader r(back, "rt.csv");
        EXPECT_EQ(r.has_temp_column(), with_temp);
        Sample s;
        for (const auto& e : in) {
            ASSERT_TRUE(r.next(s));
            EXPECT_EQ(s.seq, e.seq);
            EXPECT_EQ(s.t_ns, e.t_ns);
            EXPECT_EQ(s.gyr, e.gyr);
            EXPECT_EQ(s.acc, e.acc);
            EXPECT_EQ(s.has(kHasMag), e.has(kHasMag));
            if (e.has(kHasMag)) {
                EXPECT_EQ(s.mag, e.mag);
            }
            if (with_temp) {
                EXPECT_EQ(s.has(kHasTemp), e.has(kHasTemp));
                if (e.has(kHasTemp)) {
                    EXPECT_EQ(s.temp_c, e.temp_c);
                }
            } else {
                EXPECT_FALSE(s.has(kHasTemp));
            }
        }
        EXPECT_FALSE(r.next(s));
    }
}

TEST(ImuLogWriter, TimeColumnIsWrittenAndTheLogStillReads) {
    std::ostringstream out;
    {
        ImuLogWriter w(out, true, true);
        Sample s;
        s.valid = kHasGyr | kHasAcc;
        s.gyr = {0.01, 0.02, 0.03};
        s.acc = {0, 0, 9.81};
        s.t_ns = 5'000'000'000;
        w.write(s, "2026-12-21T17:10:03.123456Z");
        s.t_ns += 10'000'000;
        w.write(s);  // unknown: an empty field
        s.t_ns += 10'000'000;
        w.write(s, "12,3\nx");  // not a time: left out, the row stays whole
    }
    const std::string text = out.str();
    EXPECT_EQ(text.substr(0, text.find('\n')), kImudHeader + ",temp_c,time");
    EXPECT_NE(text.find(",nan,2026-12-21T17:10:03.123456Z\n"), std::string::npos) << text;
    EXPECT_NE(text.find("5.010000000,"), std::string::npos) << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);

    std::istringstream back(text);
    ImuLogReader r(back, "timed.csv");  // as replay: and imuctl process read it
    Sample s;
    std::vector<std::int64_t> t;
    while (r.next(s)) {
        EXPECT_TRUE(s.has(kHasGyr) && s.has(kHasAcc));
        EXPECT_EQ(s.gyr[2], 0.03);
        t.push_back(s.t_ns);
    }
    EXPECT_EQ(t, (std::vector<std::int64_t>{5'000'000'000, 5'010'000'000, 5'020'000'000}));
}

// A crashed writer (imud's capture, a power cut) leaves its last line without a newline.
TEST(TornLastLine, UnparsableFinalLineWithoutNewlineIsReportedAndSkipped) {
    const std::string good = kImudHeader + "\n1.0,0,0,0,0,0,9.8,1,2,3\n2.0,0,0,0,0,0,9.8,1,2,3\n";
    // (the last: the zeros a file system may leave after a power cut)
    for (const std::string& torn : {std::string("3.0,0,0"), std::string("3.0,0,0,0,0,0,9.8,1,2"),
                                    std::string("3.0,0,0,0,x"), std::string("\0\0\0", 3)}) {
        std::istringstream in(good + torn);
        ImuLogReader r(in, "cut.csv");
        Sample s;
        std::size_t n = 0;
        while (r.next(s)) ++n;
        EXPECT_EQ(n, 2u) << torn;
        EXPECT_EQ(r.torn_last_line().rfind("cut.csv:4:", 0), 0u) << r.torn_last_line();
    }
}

TEST(TornLastLine, ACompleteFinalLineWithoutNewlineIsARow) {
    std::istringstream in(kImudHeader + "\n1.0,0,0,0,0,0,9.8,1,2,3\n2.0,0,0,0,0,0,9.8,1,2,3");
    ImuLogReader r(in, "f.csv");
    Sample s;
    std::size_t n = 0;
    while (r.next(s)) ++n;
    EXPECT_EQ(n, 2u);
    EXPECT_EQ(r.torn_last_line(), "");
}

TEST(TornLastLine, ABadLineInTheMiddleIsStillAnError) {
    expect_log_error([] { read_all_imu(kImudHeader + "\n1.0,0,0\n2.0,0,0,0,0,0,9.8,1,2,3\n"); },
                     "f.csv:2:8", "too few fields");
    // and a bad last line that has its newline was written whole: an error too
    expect_log_error(
        [] { read_all_imu(kImudHeader + "\n1.0,0,0,0,0,0,9.8,1,2,3\n2.0,0,x,0,0,0,9.8,1,2,3\n"); },
        "f.csv:3:7", "not a number");
}

TEST(ImuLogWriter, SeqColumnGoesBeforeTimeAndIsIgnoredByTheReader) {
    std::ostringstream out;
    {
        ImuLogWriter w(out, true, true, true);
        Sample s;
        s.valid = kHasGyr | kHasAcc;
        s.seq = 41;
        s.t_ns = 1'000'000'000;
        w.write(s, "2026-12-21T17:10:03.123456Z");
        s.seq = 42;
        s.t_ns += 1'000'000;
        w.write(s);
    }
    const std::string text = out.str();
    EXPECT_EQ(text.substr(0, text.find('\n')), kImudHeader + ",temp_c,seq,time");
    EXPECT_NE(text.find(",nan,41,2026-12-21T17:10:03.123456Z\n"), std::string::npos) << text;
    EXPECT_NE(text.find(",nan,42,\n"), std::string::npos) << text;
    EXPECT_EQ(read_all_imu(text).size(), 2u);
}

TEST(ImuLogWriter, EmptyRecordingIsHeaderOnly) {
    std::ostringstream out;
    ImuLogWriter w(out, false);
    EXPECT_EQ(out.str(), kImudHeader + "\n");
}

// ---------------------------------------------------------------------------------------------
// The real recorded files parse completely

std::size_t count_lines(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::size_t n = 0;
    std::string line;
    while (std::getline(f, line)) ++n;
    return n;
}

TEST(RealData, BroadTrialParsesCompletely) {
    const std::string path = data_file("broad/04_undisturbed_slow_rotation_with_breaks_A.csv");
    std::ifstream f(path, std::ios::binary);
    ASSERT_TRUE(f) << "cannot open " << path << " (set IMUD_DATA_DIR)";
    ImuLogReader r(f, path);
    EXPECT_EQ(r.format(), "imud");
    EXPECT_TRUE(r.has_mag_columns());
    Sample s;
    std::size_t n = 0;
    std::int64_t last = -1;
    bool all_valid = true;
    while (r.next(s)) {
        EXPECT_GE(s.t_ns, last);
        last = s.t_ns;
        all_valid = all_valid && s.has(kHasGyr) && s.has(kHasAcc) && s.has(kHasMag);
        ++n;
    }
    EXPECT_TRUE(all_valid);
    EXPECT_EQ(n + 1, count_lines(path));  // + header
}

TEST(RealData, FusionExampleParsesCompletely) {
    const std::string path = data_file("fusion_example/sensor_data.csv");
    std::ifstream f(path, std::ios::binary);
    ASSERT_TRUE(f) << "cannot open " << path << " (set IMUD_DATA_DIR)";
    ImuLogReader r(f, path);
    EXPECT_EQ(r.format(), "fusion");
    Sample s;
    std::size_t n = 0;
    double max_g = 0;
    while (r.next(s)) {
        ++n;
        const double a = std::hypot(s.acc[0], s.acc[1], s.acc[2]);
        max_g = std::max(max_g, a / 9.80665);
    }
    EXPECT_EQ(n + 1, count_lines(path));
    // In SI after conversion: |a| is metres per second squared, not g.
    EXPECT_GT(max_g, 1.0);
    EXPECT_LT(max_g, 16.0);
}

}  // namespace
}  // namespace imud

// Every input that once broke servoscope (tests/regress/README.md), replayed
// through the binary: a verdict or a located error, never a crash, a
// sanitizer report, a hang or a silent wrong answer.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <sys/stat.h>

#include "support.hpp"

using namespace servoscope::test;

namespace {

struct Case {
  const char* args;      // after the binary, run in tests/regress
  int status;            // the exit status it must give
  const char* expected;  // in stderr, or "" (then stdout must have it, when `in_out`)
  bool in_out = false;
};

const Case kCases[] = {
    // past 9223 s, each now held and told to the digit (3 h 22 min, 20 days)
    {"check vcd-1.vcd --spec ../../specs/corridor-robot.toml --json /dev/null", 1,
     "vcd-1.vcd: violation: frame-gap 3:22:33.815123042 > 60.000 ms at 0.000000000 s", true},
    {"measure vcd-fast-time-limit.vcd", 0, "timescale 10 ns, 20d 20:12:59.30003156 captured", true},
    {"check vcd-timeout-register-model.vcd --spec ../../specs/corridor-robot.toml", 2,
     "vcd-timeout-register-model.vcd:123:1: error: time goes backwards"},
    {"check vcd-timer1-fast-pwm.vcd --spec ../../specs/corridor-robot.toml", 1,
     "chip              UNCERTAIN: the chip's pin is rebuilt only part of the way: the Timer1 registers toggle it more "
     "than 1048576 times", true},
    // 1E6 s: 11.6 days, an instant servoscope holds (epoch stamps, 1.7e9 s, are counted from the first)
    {"check csv-1.csv --spec ../../specs/corridor-robot.toml", 1, "at 11d 13:46:40.000000000000", true},
    {"measure csv-tek-trigger-1e300.csv", 2, "csv-tek-trigger-1e300.csv: error: the header puts the record's start more"},
    {"measure csv-interval-huge.csv", 2, "csv-interval-huge.csv: error: the header gives a sample interval of more than 1000 s"},
    {"measure csv-siglent-last-time-1e300.csv", 0,
     "csv-siglent-last-time-1e300.csv:7: warning: the time column says 1e+300 s where the header's sample interval", true},
    {"check csv-exc-1.csv --signal 1 --spec ../../specs/corridor-robot.toml --json -", 1, "\"signal\": \"secon\xEF\xBF\xBD", true},
    {"check timer_trace-1.txt --format timer-trace --spec ../../specs/corridor-robot.toml --json /dev/null", 1, ""},
    {"check timer_trace-1b.txt --format timer-trace --spec ../../specs/corridor-robot.toml", 1,
     "holds no complete pulse in the 3d 19:01:20.00130 captured", true},
    {"check hand-timer-trace-top0-2p63.txt --format timer-trace --spec ../../specs/corridor-robot.toml", 2,
     "hand-timer-trace-top0-2p63.txt:6:1: error: cycle 9223372036854775000 is beyond 2^62 cycles"},
    {"check timer_trace-timeout-many-pulses.txt --format timer-trace --spec ../../specs/corridor-robot.toml", 2,
     "timer_trace-timeout-many-pulses.txt:18: error: the registers toggle the pin more than 1048576 times"},
    {"check timer_trace-2.txt --format timer-trace --spec ../../specs/corridor-robot.toml --json /dev/null", 1,
     "frame-gap 18:20:13.000 > 60.000 ms", true},
    {"para --sensors sensor_log-1.csv --spec sensor_log-1.spec.toml", 2,
     "sensor_log-1.csv:2:9: error: distance 2666666666662250 in column 5 is beyond 10^9 cm"},
    {"para --sensors sensor_log-1b.csv --spec sensor_log-1.spec.toml", 2, "sensor_log-1b.csv:2:9: error: distance"},
    {"generate --spec ../../specs/corridor-robot.toml --schedule schedule-1.txt --to vcd -o /dev/null", 2,
     "schedule-1.txt:1:9: error: the schedule runs past 9000 s here"},
    {"spec spec-1.toml", 2, "spec-1.toml:1:1: error: a table header needs a name after '['"},
    {"spec spec-2.toml", 2, "spec-2.toml:1:1: error: a non-ASCII character outside a string or comment"},
    {"spec spec-3.toml", 2, "spec-3.toml:1:4: error: '}' closes a '['"},
    {"spec hand-spec-nested-40000.toml", 2, "hand-spec-nested-40000.toml:4:67: error: a key with more than 32 dotted parts"},
    {"diff run_json-protocol-object.json run_json-protocol-object.json --spec ../../specs/corridor-dynamixel.toml", 2,
     "run_json-protocol-object.json: error: not the JSON of `servoscope check` with a [dynamixel] spec"},
};

}  // namespace

TEST(Regress, EveryFindingEndsInAVerdictOrALocatedError) {
  for (const Case& c : kCases) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = run_servoscope(c.args, source_path("tests/regress"));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.err;
    EXPECT_LT(s, 10.0) << c.args;
    if (*c.expected) {
      EXPECT_NE((c.in_out ? r.out : r.err).find(c.expected), std::string::npos) << c.args << "\n" << r.out << r.err;
    }
    EXPECT_EQ(r.err.find("runtime error"), std::string::npos) << c.args << "\n" << r.err;  // UBSan
    EXPECT_EQ(r.err.find("AddressSanitizer"), std::string::npos) << c.args << "\n" << r.err;
  }
}

// File names are other people's: quotes, spaces, backquotes, $(…), a line
// end and bytes that are not UTF-8 plot correctly, run nothing, and give
// well-formed UTF-8 XML (JUnit) and HTML.
TEST(Regress, HostileFileNamesRunNothingAndGiveWellFormedReports) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed";
  const auto dir = temp_dir() / "hostile";
  std::filesystem::create_directories(dir);
  const std::string name = "a`touch RAN1`$(touch RAN2) \"q'\n\xff\xc3(.vcd";
  std::filesystem::copy_file(source_path("captures/simavr/sweep.vcd"), dir / name);
  // the shell's glob hands the name over whole, line end and all
  auto r = run_servoscope(fmt::format("check ./a*.vcd --spec '{}' --junit r.xml --html r.html --plot 'p`touch RAN3`.svg'",
                                      source_path("specs/hobby-servo-180.toml")),
                          dir.string());
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  for (const char* ran : {"RAN1", "RAN2", "RAN3"}) EXPECT_FALSE(std::filesystem::exists(dir / ran)) << ran;
  EXPECT_TRUE(std::filesystem::exists(dir / "p`touch RAN3`.svg"));
  const std::string check = fmt::format(
      "cd '{}' && python3 -c \"import sys, xml.dom.minidom as m; m.parse('r.xml'); "
      "open('r.html', encoding='utf-8', errors='strict').read(); m.parse('p\\`touch RAN3\\`.svg')\"",
      dir.string());
  EXPECT_EQ(std::system(check.c_str()), 0) << "JUnit, HTML or SVG is not well-formed UTF-8";
}

// A VCD that declares 200 000 one-bit signals: signal selection is linear
// (one flag a signal), not quadratic as it was (10^5 took 5.7 s, 10^6 ten
// minutes), and the error lists a few of them.
TEST(Regress, AHugeHeaderIsReadInLinearTime) {
  std::string v = "$timescale 1us $end\n";
  for (int i = 0; i < 200000; ++i) v += fmt::format("$var wire 1 s{} sig{} $end\n", i, i);
  v += "$enddefinitions $end\n#0\n0s0\n#10\n";
  const std::string file = write_file("regress/wide.vcd", v);
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run_servoscope(fmt::format("check '{}' --spec specs/hobby-servo-180.toml", file));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("200000 channels, 0 of them like a servo signal by the spec; choose one with --signal"),
            std::string::npos) << r.err.substr(0, 300);
  EXPECT_LT(s, 30.0);  // about 0.3 s here; the quadratic selection took minutes
  auto one = run_servoscope(fmt::format("measure '{}' --signal sig199999", file));
  EXPECT_EQ(one.status, 0) << one.err;
}

// Lines and files past their limits are refused with their location, never
// buffered whole (a 2 GiB line took 4 GB of memory and a minute before).
TEST(Regress, OverlongLinesAndFilesAreRefusedEarly) {
  const std::string spec = source_path("specs/corridor-robot.toml");
  const std::string log = write_file("regress/long.csv", "time_s,s1,s2,s3,s4,s5,s6\n" + std::string(100000, '1') + "\n");
  auto a = run_servoscope(fmt::format("para --sensors '{}' --spec '{}'", log, spec));
  EXPECT_EQ(a.status, 2);
  EXPECT_NE(a.err.find("long.csv:2: error: a line longer than 64 KiB"), std::string::npos) << a.err;
  const std::string trace = write_file("regress/long.txt", "# servoscope timer-trace 1\n" + std::string(10000, '#'));
  auto b = run_servoscope(fmt::format("measure '{}' --format timer-trace", trace));
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.err.find("long.txt:2: error: a line longer than 4 KiB"), std::string::npos) << b.err;
  const std::string sched = write_file("regress/huge-schedule.txt", "1s angle=90\n");
  std::filesystem::resize_file(sched, 17u << 20);  // sparse: 17 MiB without writing them
  auto c = run_servoscope(fmt::format("generate --spec '{}' --schedule '{}' --to vcd -o /dev/null", spec, sched));
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("a schedule file larger than 16 MiB"), std::string::npos) << c.err;
  const std::string big = write_file("regress/big.toml", "[pulse]\nmin_ms = 1\nmax_ms = 2\n");
  std::filesystem::resize_file(big, 2u << 20);
  auto d = run_servoscope(fmt::format("spec '{}'", big));
  EXPECT_EQ(d.status, 2);
  EXPECT_NE(d.err.find("a spec file larger than 1 MiB"), std::string::npos) << d.err;
}

// A report written to a device, a FIFO or through a symbolic link: the
// device stays a device (a temporary renamed over /dev/null once replaced it
// with a regular file when the suite ran as root), the FIFO's reader gets the
// report, the link still points where it did.
TEST(Regress, OutputsToDevicesFifosAndLinksKeepThem) {
  namespace fs = std::filesystem;
  auto r = run_servoscope("check captures/simavr/sweep.vcd --spec specs/hobby-servo-180.toml --json /dev/null --junit /dev/null");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_TRUE(fs::is_character_file(fs::symlink_status("/dev/null")));

  const fs::path fifo = temp_dir() / "regress-fifo", got = temp_dir() / "regress-fifo.out";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string cmd = fmt::format("cd '{}' && (cat '{}' > '{}' &) && '{}' measure captures/simavr/sweep.vcd --json '{}'",
                                      SERVOSCOPE_SOURCE_DIR, fifo.string(), got.string(), binary(), fifo.string());
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  for (int i = 0; i < 100 && read_file(got.string()).find("\"width_s\"") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_NE(read_file(got.string()).find("\"count\": 170"), std::string::npos) << read_file(got.string());
  EXPECT_TRUE(fs::is_fifo(fifo));

  const fs::path real = temp_dir() / "regress-real.json", link = temp_dir() / "regress-link.json";
  write_file("regress-real.json", "old");
  fs::remove(link);
  fs::create_symlink(real, link);
  EXPECT_EQ(run_servoscope(fmt::format("measure captures/simavr/sweep.vcd --json '{}'", link.string())).status, 0);
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_NE(read_file(real.string()).find("\"count\": 170"), std::string::npos);
  auto dir = run_servoscope(fmt::format("measure captures/simavr/sweep.vcd --json '{}'", temp_dir().string()));
  EXPECT_EQ(dir.status, 2);
  EXPECT_NE(dir.err.find("it is a directory"), std::string::npos) << dir.err;
}

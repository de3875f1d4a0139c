// servoscope watch on real streams, and check stopped by a signal: the
// binary reads a pipe this test writes at the servo's own pace (20 ms a
// frame), so the truth is the writer's schedule and the wall clock.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "support.hpp"

using namespace servoscope::test;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kHead =
    "$timescale 1ns $end\n$scope module top $end\n$var wire 1 ! servo $end\n$upscope $end\n$enddefinitions $end\n#0\n0!\n";

std::string frame(int k, int width_ns = 1'500'000) {
  const long t = static_cast<long>(k) * 20'000'000 + 1000;
  return fmt::format("#{}\n1!\n#{}\n0!\n", t, t + width_ns);
}

// The binary with `args`, its standard input a pipe this test writes, its
// standard output a pipe this test reads; standard error to a file.
struct Child {
  pid_t pid = -1;
  int in = -1, out = -1;
  std::string err_file, out_text;

  explicit Child(const std::string& args) {
    int pin[2], pout[2];
    EXPECT_EQ(::pipe(pin), 0);
    EXPECT_EQ(::pipe(pout), 0);
    err_file = (temp_dir() / fmt::format("watch-{}.err", ::getpid() + (counter++))).string();
    pid = ::fork();
    if (pid == 0) {
      ::dup2(pin[0], 0);
      ::dup2(pout[1], 1);
      ::close(pin[1]);
      ::close(pout[0]);
      ::unsetenv("GITHUB_ACTIONS");
      const std::string cmd = "exec '" + binary() + "' " + args + " 2>'" + err_file + "'";
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(pin[0]);
    ::close(pout[1]);
    in = pin[1];
    out = pout[0];
    ::fcntl(out, F_SETFL, O_NONBLOCK);
    std::signal(SIGPIPE, SIG_IGN);
  }
  void write(const std::string& s) const { EXPECT_EQ(::write(in, s.data(), s.size()), static_cast<ssize_t>(s.size())); }
  // Waits until the child has read all that was written (a sanitized
  // binary takes a while to start), at most 20 s.
  void drained() const {
    for (int i = 0, n = 1; i < 2000 && n > 0; ++i) {
      if (::ioctl(in, FIONREAD, &n) != 0) return;
      if (n > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // What the child has printed so far (waiting up to `ms` for more).
  const std::string& read(int ms) {
    pollfd p{out, POLLIN, 0};
    while (::poll(&p, 1, ms) > 0) {
      char buf[4096];
      const ssize_t n = ::read(out, buf, sizeof buf);
      if (n <= 0) break;
      out_text.append(buf, static_cast<std::size_t>(n));
      ms = 0;
    }
    return out_text;
  }
  int stop_and_wait(int sig) {
    if (sig) ::kill(pid, sig);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the signal first, as a terminal's Ctrl-C
    ::close(in);
    int st = 0;
    ::waitpid(pid, &st, 0);
    read(100);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  std::string err() const { return read_file(err_file); }
  static inline int counter = 0;
};

}  // namespace

// A servo streamed at its own pace: the violation line of frame 30 (2.5 ms)
// appears within a second of its pulse reaching the pipe; Ctrl-C then ends
// the watch with check's report of what was read, and its JSON.
TEST(Watch, AViolationIsPrintedWhileTheStreamRunsAndCtrlCGivesTheReport) {
  const std::string json = (temp_dir() / "watch.json").string();
  Child c(fmt::format("watch - --spec '{}' --every 1s --json '{}'", source_path("specs/hobby-servo-180.toml"), json));
  c.write(kHead);
  const auto t0 = Clock::now();
  Clock::time_point written{};
  double seen_after = -1;
  for (int k = 0; k < 75; ++k) {
    c.write(frame(k, k == 30 ? 2'500'000 : 1'500'000));
    if (k == 30) written = Clock::now();
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(20 * (k + 1)));
    if (seen_after < 0 && c.read(0).find("violation: pulse-width 2.500 ms > 2.020 ms at 0.600001000 s") != std::string::npos)
      seen_after = std::chrono::duration<double>(Clock::now() - written).count();
  }
  EXPECT_GE(seen_after, 0) << c.read(200);
  EXPECT_LT(seen_after, 1.0);
  // not a terminal: the plain summary line, at least once in 1.5 s
  EXPECT_NE(c.read(0).find("watch: <stdin> at "), std::string::npos) << c.out_text;
  const int status = c.stop_and_wait(SIGINT);
  EXPECT_EQ(status, 1) << c.err();
  EXPECT_NE(c.out_text.find("<stdin>: FAIL  signal top.servo, vcd"), std::string::npos) << c.out_text;
  EXPECT_NE(c.out_text.find("watched until SIGINT"), std::string::npos) << c.out_text;
  const auto j = nlohmann::json::parse(read_file(json));
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["count"], 75);
  EXPECT_EQ(j["violations"].size(), 1u);
}

// check stopped by SIGTERM on a pipe with nothing wrong in what it read:
// never a pass — UNCERTAIN, interrupted, exit 1, the reports written.
TEST(Watch, AnInterruptedCheckIsNeverAPass) {
  const std::string junit = (temp_dir() / "interrupted.xml").string();
  Child c(fmt::format("check - --spec '{}' --junit '{}' --json -", source_path("specs/hobby-servo-180.toml"), junit));
  c.write(kHead);
  for (int k = 0; k < 20; ++k) c.write(frame(k));
  c.drained();  // the signal comes once check has read what was sent, as a user's does
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const int status = c.stop_and_wait(SIGTERM);
  EXPECT_EQ(status, 1) << c.err();
  const auto j = nlohmann::json::parse(c.out_text);
  EXPECT_EQ(j["verdict"], "uncertain");
  EXPECT_EQ(j["count"], 20);
  ASSERT_EQ(j["uncertain"].size(), 1u);
  EXPECT_EQ(j["uncertain"][0]["figure"], "interrupted");
  EXPECT_NE(j["uncertain"][0]["reason"].get<std::string>().find("interrupted by SIGTERM after"), std::string::npos);
  EXPECT_NE(read_file(junit).find("interrupted by SIGTERM"), std::string::npos);
}

// A stream that turns to garbage: the located error, exit 2, and the report
// of what came before it, marked.
TEST(Watch, AStreamThatBreaksOffIsAnErrorWithTheReportBeforeIt) {
  std::string v = kHead;
  for (int k = 0; k < 10; ++k) v += frame(k);
  v += "#5\n1!\n";  // time goes backwards, on line 48
  const std::string in = write_file("watch/broken.vcd", v);
  const auto r = run_servoscope(fmt::format("watch - --spec specs/hobby-servo-180.toml --json -"), SERVOSCOPE_SOURCE_DIR, in);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("<stdin>:48:1: error: time goes backwards"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["count"], 10);
  EXPECT_EQ(j["verdict"], "uncertain");
  EXPECT_EQ(j["uncertain"][0]["figure"], "input");
}

// A file another program appends to (--follow), ended by --duration; a
// zipped session is refused with what to do instead.
TEST(Watch, FollowsAGrowingFileAndRefusesWholeFileFormats) {
  const std::string file = write_file("watch/growing.vcd", std::string(kHead) + frame(0));
  std::thread writer([&] {
    for (int k = 1; k < 40; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      std::ofstream(file, std::ios::app) << frame(k);
    }
  });
  const auto r = run_servoscope(fmt::format("watch '{}' --follow --duration 1500ms --spec specs/hobby-servo-180.toml", file));
  writer.join();
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("PASS  signal top.servo"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("watched until --duration ran out"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("width          40"), std::string::npos) << r.out;
  const std::string sr = write_file("watch/session.sr", std::string("PK\x03\x04", 4) + std::string(100, '\0'));
  const auto z = run_servoscope(fmt::format("watch '{}' --spec specs/hobby-servo-180.toml", sr));
  EXPECT_EQ(z.status, 2);
  EXPECT_NE(z.err.find("a sigrok session (.sr) is a zip, read whole once it is written: `servoscope check` it"),
            std::string::npos)
      << z.err;
}

// Debian's sigrok-cli streaming its demo device as VCD into watch, stopped
// by SIGINT to the whole pipeline, as a terminal's Ctrl-C sends it: a
// report of what was read, no crash, memory well under the 32 MB a day's
// watch may take. (--samples, not --continuous: sigrok-cli 0.7.2's VCD
// output writes only "#-nan" when continuous.) The demo's D0 is a fast
// pattern, not a servo: every pulse fails.
TEST(Watch, SigrokCliDemoStreamedUntilCtrlC) {
  if (std::system("command -v sigrok-cli >/dev/null 2>&1 && test -x /usr/bin/time") != 0)
    GTEST_SKIP() << "sigrok-cli or GNU time (/usr/bin/time) is not installed";
  const std::string json = (temp_dir() / "sigrok.json").string(), rss = (temp_dir() / "sigrok.rss").string();
  // timeout signals its whole process group, as a terminal's Ctrl-C does
  const std::string script = write_file(
      "sigrok-watch.sh",
      "timeout -s INT 3 sh -c \"sigrok-cli -d demo --config samplerate=100k --samples 100000000 -O vcd -C D0 | "
      "/usr/bin/time -f %M -o '" + rss + "' '" + binary() + "' watch - --spec specs/hobby-servo-180.toml --json '" +
          json + "' --max-lines 1\"\n");
  const auto r = run_servoscope("--version >/dev/null; sh '" + script + "'", SERVOSCOPE_SOURCE_DIR, "/dev/null");
  EXPECT_NE(r.out.find("<stdin>: FAIL  signal libsigrok.D0, vcd, timescale 10 us"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.out.find("watched until SIGINT"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("further pulse-width violations are counted, not printed"), std::string::npos) << r.out;
  EXPECT_EQ(r.err.find("rror"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(read_file(json));
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_GT(j["count"].get<int>(), 1000);  // 100 kS/s for about 3 s
  // GNU time writes "Command exited with non-zero status 1" first: the figure is the last line
  std::string t = read_file(rss);
  while (!t.empty() && t.back() == '\n') t.pop_back();
  const long kb = std::stol(t.substr(t.rfind('\n') + 1));
  EXPECT_LT(kb, 32 * 1024);
}

// servoscope in CI: GitHub Actions annotations and the Markdown step summary.
// The capture is written here with its violations placed on purpose, so the
// annotations can be held to it: each names the line of the capture where its
// pulse rises, and the ten GitHub shows are the ones the rule says.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support.hpp"
#include "text_match.hpp"

using namespace servoscope::test;

namespace {

// Channel 0: 1.5 ms every 20 ms, but 2.5 ms in frame 3 and 3.0 ms in frame 7.
// Channel 1: every 30 ms (beyond the 22 ms period limit), 2.2 ms in its even
// frames (beyond 2.02 ms). A change-only Saleae Logic 2 export.
std::string faulty_capture() {
  std::map<long, std::map<int, int>> changes;  // µs → channel → level
  for (int f = 0; f < 10; ++f) {
    const long rise = 1000 + 20000L * f;
    changes[rise][0] = 1;
    changes[rise + (f == 3 ? 2500 : f == 7 ? 3000 : 1500)][0] = 0;
  }
  for (int f = 0; f < 7; ++f) {
    const long rise = 5000 + 30000L * f;
    changes[rise][1] = 1;
    changes[rise + (f % 2 == 0 ? 2200 : 1500)][1] = 0;
  }
  std::string s = "Time [s],Channel 0,Channel 1\n0.000000000,0,0\n";
  int level[2] = {};
  for (auto& [us, set] : changes) {
    for (auto [ch, l] : set) level[ch] = l;
    s += fmt::format("{:.9f},{},{}\n", us * 1e-6, level[0], level[1]);
  }
  return s;
}

std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.starts_with(prefix)) out.push_back(l);
  return out;
}

std::vector<std::string> file_lines(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream in(read_file(path));
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(Annotations, TheTenGitHubShowsAreTheOnesThatMatter) {
  const std::string f = write_file("ci/faulty.csv", faulty_capture());
  const std::string spec = source_path("specs/hobby-servo-180.toml");
  const std::string args = fmt::format("check '{}' --spec '{}' --signal 'Channel 0' --signal 'Channel 1'", f, spec);
  auto r = run_servoscope(args + " --annotations github");
  ASSERT_EQ(r.status, 1) << r.err;
  const auto errors = lines_starting(r.out, "::error");
  ASSERT_EQ(errors.size(), 10u) << r.out;  // GitHub shows ten errors a step: nine violations and the summary

  auto j = run_servoscope(args + " --json -");
  const auto results = nlohmann::json::parse(j.out);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0]["violation_counts"]["pulse-width"], 2);
  EXPECT_EQ(results[1]["violation_counts"]["period"], 6);
  EXPECT_EQ(results[1]["violation_counts"]["pulse-width"], 4);

  // first the first violation of each rule of each signal, the largest
  // excess over its limit first: period 30 ms / 22 ms, then 2.5 ms / 2.02 ms,
  // then 2.2 ms / 2.02 ms; then the rest by excess: Channel 0's 3.0 ms
  const std::vector<std::string> titles{"period (Channel 1)", "pulse-width (Channel 0)", "pulse-width (Channel 1)",
                                        "pulse-width (Channel 0)"};
  for (std::size_t i = 0; i < titles.size(); ++i)
    EXPECT_NE(errors[i].find("title=servoscope%3A " + titles[i] + "::"), std::string::npos) << i << ": " << errors[i];
  EXPECT_NE(errors[1].find("2.500 ms > 2.020 ms"), std::string::npos) << errors[1];
  EXPECT_NE(errors[3].find("3.000 ms > 2.020 ms"), std::string::npos) << errors[3];

  // each annotation's line is the capture's row where its pulse rises
  const auto rows = file_lines(f);
  const std::string where = R"(^::error file=([^,]+),line=(\d+),title=[^:]+::.* at ([0-9.]+) s)";
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const auto m = match(errors[i], where);
    ASSERT_FALSE(m.empty()) << errors[i];
    EXPECT_EQ(m[1], f);
    const std::size_t line = std::stoul(m[2]);
    ASSERT_LE(line, rows.size());
    const double row_time = std::stod(rows[line - 1].substr(0, rows[line - 1].find(',')));
    // a period violation is placed at the rise that ends the period
    EXPECT_NEAR(row_time, std::stod(m[3]), 1e-9) << errors[i];
  }
  // the summary: every count, and how many the annotations show
  EXPECT_NE(errors.back().find("title=servoscope%3A FAIL::0 of 2 signals passed, 2 failed, 0 uncertain; 12 violations "
                               "(pulse-width 6, period 6); 9 shown"),
            std::string::npos)
      << errors.back();
}

// Auto mode: on in a GitHub Actions job, off with --quiet or when the JSON
// has standard output; the workspace prefix is taken off paths.
TEST(Annotations, OnByThemselvesInAGitHubJob) {
  const std::string f = write_file("ci/auto/faulty.csv", faulty_capture());
  const std::string spec = source_path("specs/hobby-servo-180.toml");
  const std::string base = fmt::format("check '{}' --spec '{}' --signal 'Channel 0'", f, spec);
  const std::string gha = fmt::format("GITHUB_ACTIONS=true GITHUB_WORKSPACE='{}'", (temp_dir() / "ci").string());
  auto on = run_servoscope(base, SERVOSCOPE_SOURCE_DIR, "/dev/null", gha);
  EXPECT_EQ(on.status, 1);
  const auto errors = lines_starting(on.out, "::error");
  ASSERT_EQ(errors.size(), 3u) << on.out;  // two violations and the summary
  EXPECT_TRUE(errors[0].starts_with("::error file=auto/faulty.csv,line=")) << errors[0];
  EXPECT_TRUE(lines_starting(run_servoscope(base).out, "::").empty());
  EXPECT_TRUE(lines_starting(run_servoscope(base + " --quiet", SERVOSCOPE_SOURCE_DIR, "/dev/null", gha).out, "::").empty());
  auto json = run_servoscope(base + " --json -", SERVOSCOPE_SOURCE_DIR, "/dev/null", gha);
  EXPECT_TRUE(nlohmann::json::accept(json.out)) << json.out;
  auto clash = run_servoscope(base + " --json - --annotations github");
  EXPECT_EQ(clash.status, 2);
  EXPECT_NE(clash.err.find("cannot share standard output"), std::string::npos) << clash.err;
}

// A passing run is one notice; what could not be judged is a notice too; an
// unreadable spec is an error at its line; properties are escaped.
TEST(Annotations, PassesNoticesAndSpecErrors) {
  auto pass = run_servoscope("check captures/simavr/sweep.vcd --signal OC1A --spec specs/hobby-servo-180.toml --annotations github");
  EXPECT_EQ(pass.status, 0) << pass.err;
  EXPECT_TRUE(lines_starting(pass.out, "::error").empty()) << pass.out;
  const auto notices = lines_starting(pass.out, "::notice");
  ASSERT_EQ(notices.size(), 2u) << pass.out;
  EXPECT_NE(notices[0].find("file=captures/simavr/sweep.vcd,title=servoscope%3A register-mismatch not judged (logic.OC1A)::OC1A is driven by Timer1, and the capture does not trace TCCR1A, TCCR1B"), std::string::npos) << notices[0];
  EXPECT_EQ(notices[1], "::notice title=servoscope%3A PASS::1 of 1 signal passed, 0 failed, 0 uncertain");

  const std::string bad = write_file("ci/bad,spec.toml", "[pulse]\nmin_ms = 1.0\nmax_ms = x\n");
  auto e = run_servoscope(fmt::format("check captures/simavr/sweep.vcd --spec '{}' --annotations github", bad));
  EXPECT_EQ(e.status, 2);
  const auto errors = lines_starting(e.out, "::error");
  ASSERT_EQ(errors.size(), 1u) << e.out;
  std::string escaped = bad;
  escaped.replace(escaped.find(','), 1, "%2C");
  EXPECT_TRUE(errors[0].starts_with("::error file=" + escaped + ",line=3,col=10,title=servoscope%3A cannot read::"))
      << errors[0];
}

// The step summary: appended (every step of a job adds its own), a row per
// signal with the figures the JSON has, a row per rule (over all the signals).
TEST(Summary, AMarkdownVerdictAppendedPerRun) {
  const std::string f = write_file("ci/summary.csv", faulty_capture());
  const std::string spec = source_path("specs/hobby-servo-180.toml");
  const std::string md = (temp_dir() / "ci/summary.md").string();
  const std::string args = fmt::format("check '{}' --spec '{}' --signal 'Channel 0' --signal 'Channel 1' --summary '{}'", f, spec, md);
  EXPECT_EQ(run_servoscope(args).status, 1);
  EXPECT_EQ(run_servoscope(args + " --quiet").status, 1);
  const std::string text = read_file(md);
  EXPECT_EQ(lines_starting(text, "### servoscope: FAIL").size(), 2u) << text;
  EXPECT_NE(text.find(fmt::format("| {} | Channel 0 | Generic hobby servo, 180° | FAIL | 10 | 1.500 ms | 3.000 ms | 20.000 ms | "
                                  "pulse-width 2 |",
                                  f)),
            std::string::npos)
      << text;
  // with several signals a rule is one row: who failed it, how many passed
  EXPECT_NE(text.find("| period | FAIL | Channel 1 (6 violations); 1 passed |"), std::string::npos) << text;
  EXPECT_NE(text.find("| frame-gap | pass | all 2 passed |"), std::string::npos) << text;
  // with one, a row per rule as before
  const std::string one = (temp_dir() / "ci/summary-one.md").string();
  run_servoscope(fmt::format("check '{}' --spec '{}' --signal 'Channel 1' --summary '{}'", f, spec, one));
  EXPECT_NE(read_file(one).find(fmt::format("| {} | Channel 1 | period | FAIL (6 violations) |", f)), std::string::npos)
      << read_file(one);
  auto nowhere = run_servoscope(fmt::format("check '{}' --spec '{}' --summary /nonexistent/dir/s.md", f, spec));
  EXPECT_EQ(nowhere.status, 2);
  EXPECT_NE(nowhere.err.find("cannot write the summary"), std::string::npos) << nowhere.err;
}

// JUnit for GitLab and Jenkins: times and a timestamp on every suite, the
// figures in <system-out>, the plots attached; classname and name stay the
// same from run to run (GitLab keys its test history on them).
TEST(JUnit, TimesFiguresAndAttachedPlots) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
  const std::string f = write_file("ci/junit.csv", faulty_capture());
  const std::string spec = source_path("specs/hobby-servo-180.toml");
  const std::string xml = (temp_dir() / "ci/junit.xml").string(), plot = (temp_dir() / "ci/plot.svg").string();
  const std::string args = fmt::format("check '{}' --spec '{}' --signal 'Channel 0' --signal 'Channel 1' --junit '{}'", f, spec, xml);
  ASSERT_EQ(run_servoscope(args + fmt::format(" --plot '{}'", plot)).status, 1);
  const std::string x = read_file(xml);
  const std::string suite = R"re(<testsuite name="([^"]+)" [^>]* time="([0-9.]+)" timestamp="(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d)">)re";
  std::vector<std::string> suites;
  for (const auto& m : match_all(x, suite)) {
    suites.push_back(m[1]);
    EXPECT_GT(std::stod(m[2]), 0.0);
    EXPECT_LT(std::stod(m[2]), 60.0);
  }
  EXPECT_EQ(suites, (std::vector<std::string>{f + ":Channel 0", f + ":Channel 1"})) << x;
  EXPECT_NE(x.find("<testcase classname=\"" + f + ":Channel 1\" name=\"period\" file=\"" + f + "\" time=\""), std::string::npos);
  EXPECT_NE(x.find("width 10: min 1.500 ms mean 1.750 ms max 3.000 ms"), std::string::npos) << x;
  // each signal's plot, named in its suite and on disk
  for (const char* sig : {"Channel_0", "Channel_1"}) {  // spaces in file names become _
    const std::string p = (temp_dir() / "ci" / fmt::format("plot-{}.svg", sig)).string();
    EXPECT_NE(x.find("[[ATTACHMENT|" + p + "]]"), std::string::npos) << p << "\n" << x;
    EXPECT_TRUE(std::filesystem::exists(p)) << p;
  }
  // a second run: the same suites and testcases, whatever the clock says
  ASSERT_EQ(run_servoscope(args).status, 1);
  const std::string clock = R"( time="[0-9.]+"| timestamp="[0-9T:-]+"|<system-out>[^<]*</system-out>)";
  const std::string again = read_file(xml);
  EXPECT_EQ(replace(again, clock, ""), replace(x, clock, ""));
}

// The progress line: on a terminal (a pseudo-terminal from script(1) here),
// erased before the report; never in a pipe, with --quiet, or in CI.
TEST(Progress, OnlyOnATerminalAndErased) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) is not installed";
  const std::string typescript = (temp_dir() / "ci/typescript").string();
  std::filesystem::create_directories(temp_dir() / "ci");
  auto on_tty = [&](const std::string& env, const std::string& args) {
    const std::string cmd = fmt::format("cd '{}' && env -u CI -u GITHUB_ACTIONS -u GITLAB_CI SERVOSCOPE_PROGRESS_AFTER=0 {} "
                                        "script -qfec \"'{}' {}\" '{}' >/dev/null 2>&1",
                                        SERVOSCOPE_SOURCE_DIR, env, binary(), args, typescript);
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return read_file(typescript);
  };
  const std::string measure = "measure captures/simavr/sweep.vcd";
  const std::string shown = on_tty("", measure);
  const auto line = shown.find("\rservoscope: ");
  ASSERT_NE(line, std::string::npos) << shown;
  EXPECT_NE(shown.find(" read (100 %)", line), std::string::npos) << shown;
  // erased (carriage return, clear to the end of the line) before the figures
  const auto erased = shown.find("\r\033[K", line + 1);
  ASSERT_NE(erased, std::string::npos) << shown;
  EXPECT_LT(erased, shown.find("sweep.vcd: signal"));
  // standard error's: JSON on standard output does not stop it
  EXPECT_NE(on_tty("", measure + " --json -").find("\rservoscope: "), std::string::npos);
  EXPECT_EQ(on_tty("CI=true", measure).find("\rservoscope: "), std::string::npos);
  EXPECT_EQ(on_tty("", "check captures/simavr/sweep.vcd --spec specs/hobby-servo-180.toml --quiet").find("\rservoscope: "),
            std::string::npos);
  EXPECT_NE(on_tty("", "check captures/simavr/sweep.vcd --spec specs/hobby-servo-180.toml").find("\rservoscope: "),
            std::string::npos);
  // a pipe: never
  auto piped = run_servoscope(measure, SERVOSCOPE_SOURCE_DIR, "/dev/null", "SERVOSCOPE_PROGRESS_AFTER=0");
  EXPECT_EQ(piped.err.find("read ("), std::string::npos) << piped.err;
}

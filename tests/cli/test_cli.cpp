// The binary as a user runs it: exit statuses, messages, and golden reports.
// Over 400 lines because it is the one suite that runs the binary: each case
// is a command line and its observable outcome, grouped by subcommand.
// Regenerate the golden files with SERVOSCOPE_UPDATE_GOLDEN=1 after a
// deliberate change of a report, and review the diff.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "para/reference_table.hpp"
#include "support.hpp"
#include "text_match.hpp"

using namespace servoscope;
using test::run_servoscope;
namespace fs = std::filesystem;
const pa_control PA_CONTROL_DEFAULT_VALUE = PA_CONTROL_DEFAULT;

namespace {

// A servo train at 1 µs ticks with one fault of each kind, written by the test
// so its truth is known: a 2.503 ms pulse, a 25 ms frame, a 100 ms loss of
// signal, and 1.2 s held at 180°.
std::string faults_vcd() {
  std::string s = "$timescale 1 us $end\n$scope module bench $end\n$var wire 1 ! servo $end\n$upscope $end\n"
                  "$enddefinitions $end\n#0\n0!\n";
  long t = 1000;
  auto pulse = [&](long width, long period) {
    s += fmt::format("#{}\n1!\n#{}\n0!\n", t, t + width);
    t += period;
  };
  for (int i = 0; i < 10; ++i) pulse(1500, 20000);
  pulse(2503, 20000);                             // pulse-width
  pulse(1500, 25000);                             // period
  pulse(1500, 100000);                            // frame-gap
  for (int i = 0; i < 60; ++i) pulse(2000, 20000);  // end-dwell: 1.2 s at 180°
  for (int i = 0; i < 5; ++i) pulse(1500, 20000);
  return s;
}

struct Fixture : ::testing::Test {
  static inline std::string dir;
  static void SetUpTestSuite() {
    dir = (test::temp_dir() / "cli").string();
    fs::create_directories(dir);
    test::write_file("cli/faults.vcd", faults_vcd());
    fs::copy_file(test::source_path("captures/simavr/sweep.vcd"), dir + "/sweep.vcd", fs::copy_options::overwrite_existing);
    fs::copy_file(test::source_path("specs/hobby-servo-180.toml"), dir + "/hobby.toml", fs::copy_options::overwrite_existing);
  }
  static test::RunResult run(const std::string& args) { return run_servoscope(args, dir); }
  static std::string file(const std::string& name) { return test::read_file(dir + "/" + name); }
};

using test::golden;
using test::without_clock;

}  // namespace

using Cli = Fixture;

TEST_F(Cli, UsageErrorsExit2) {
  auto r = run("");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("A subcommand is required"), std::string::npos) << r.err;
  EXPECT_EQ(run("measure").status, 2);
  EXPECT_EQ(run("check sweep.vcd").status, 2);  // --spec is required
  EXPECT_EQ(run("measure sweep.vcd --bogus").status, 2);
  EXPECT_EQ(run("measure sweep.vcd --polarity sideways").status, 2);
}

TEST_F(Cli, HelpTeachesAndExits0) {
  auto r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("Exit status: 0 all checks pass"), std::string::npos);
  auto c = run("check --help");
  EXPECT_EQ(c.status, 0);
  EXPECT_NE(c.out.find("--junit"), std::string::npos);
  EXPECT_NE(c.out.find("Rules: signal (no pulses never passes), pulse-width, period, frame-gap, end-dwell"),
            std::string::npos);
  EXPECT_NE(c.out.find("UNCERTAIN, never PASS"), std::string::npos);
}

TEST_F(Cli, MeasureSweepGolden) {
  auto r = run("measure sweep.vcd");
  EXPECT_EQ(r.status, 0) << r.err;
  golden("measure-sweep.txt", r.out);
}

TEST_F(Cli, CheckSweepPasses) {
  auto r = run("check sweep.vcd --spec hobby.toml --json sweep.json --junit sweep.xml");
  EXPECT_EQ(r.status, 0) << r.err;
  golden("check-sweep.txt", r.out);
  golden("check-sweep.json", file("sweep.json"));
  golden("check-sweep.junit.xml", file("sweep.xml"));
}

// The sweep's figures against the firmware that made them: the steps table
// of firmware/servo_sweep.c (ticks of 0.5 µs: 16 MHz / 8, frames held), not
// the golden files. Every pulse is the table's width within one CPU cycle
// and the 10 ns grid, but the first frame of each new step, which the
// simulator work-around stretches by a few µs (documented in the firmware).
TEST_F(Cli, SweepFollowsTheFirmwaresSchedule) {
  const std::string fw = test::read_file(test::source_path("firmware/servo_sweep.c"));
  ASSERT_NE(fw.find("#define TICKS_PER_MS 2000u"), std::string::npos);
  std::vector<double> expected;
  std::set<std::size_t> new_step;
  for (const auto& m : test::match_all(fw, R"(\{(\d+), (\d+)\}, /\*)")) {
    if (!expected.empty()) new_step.insert(expected.size());
    for (int k = 0; k < std::stoi(m[2]); ++k) expected.push_back(std::stoi(m[1]) * 0.5e-6);
  }
  ASSERT_EQ(new_step.size(), 5u);
  auto r = run("measure sweep.vcd --pulses --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  const auto& pulses = j["pulses"];
  ASSERT_EQ(pulses.size(), expected.size());
  EXPECT_EQ(j["count"], expected.size());
  double sum = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const double w = pulses[i]["width_s"].get<double>(), d = w - expected[i];
    sum += expected[i];
    if (new_step.count(i)) {
      EXPECT_GT(d, 0) << "pulse " << i;
      EXPECT_LT(d, 10e-6) << "pulse " << i;
    } else {
      EXPECT_LE(std::abs(d), 62.5e-9 + 10e-9) << "pulse " << i << ": " << w << " s, the firmware's " << expected[i];
    }
    if (i + 1 < expected.size() && !new_step.count(i) && !new_step.count(i + 1)) {
      EXPECT_LE(std::abs(pulses[i]["period_s"].get<double>() - 20e-3), 62.5e-9 + 10e-9) << "period " << i;
    }
  }
  EXPECT_NEAR(j["width_s"]["mean"].get<double>(), sum / static_cast<double>(expected.size()), 1e-6);
  EXPECT_NEAR(j["width_s"]["min"].get<double>(), 1.0e-3, 72.5e-9);
  EXPECT_NEAR(j["width_s"]["max"].get<double>(), 2.0e-3, 10e-6);
  // the signals: the pin and the registers the firmware's _traces declare
  auto sig = run("signals sweep.vcd");
  EXPECT_NE(sig.out.find("logic.OC1A "), std::string::npos) << sig.out;  // AVR_MCU_VCD_PORT_PIN('B', 1, "OC1A")
  int n = 0;
  for (const auto& m : test::match_all(fw, R"re(AVR_MCU_VCD_SYMBOL\("(\w+)"\))re")) {
    EXPECT_NE(sig.out.find("logic." + m[1] + " "), std::string::npos) << m[1];
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_NE(sig.out.find(fmt::format("{} variables", n + 1)), std::string::npos) << sig.out;
}

TEST_F(Cli, CheckFaultsFindsEveryRule) {
  auto r = run("check faults.vcd --spec hobby.toml --json faults.json --junit faults.xml");
  EXPECT_EQ(r.status, 1) << r.err;
  golden("check-faults.txt", r.out);
  golden("check-faults.json", file("faults.json"));
  golden("check-faults.junit.xml", file("faults.xml"));
  auto j = nlohmann::json::parse(file("faults.json"));
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_EQ(j["violation_counts"]["pulse-width"], 1);
  EXPECT_EQ(j["violation_counts"]["period"], 1);
  EXPECT_EQ(j["violation_counts"]["frame-gap"], 1);
  EXPECT_EQ(j["violation_counts"]["end-dwell"], 1);
  // each violation's figures against what faults_vcd() wrote
  std::map<std::string, std::pair<double, double>> seen;  // rule → (at, measured)
  for (auto& v : j["violations"]) seen[v["rule"]] = {v["at_s"].get<double>(), v["measured"].get<double>()};
  EXPECT_DOUBLE_EQ(seen["pulse-width"].first, 0.201);    // the 11th pulse: 1 ms + 10 × 20 ms
  EXPECT_DOUBLE_EQ(seen["pulse-width"].second, 2.503e-3);
  EXPECT_DOUBLE_EQ(seen["period"].first, 0.221);         // the 12th rise: the next comes 25 ms later
  EXPECT_DOUBLE_EQ(seen["period"].second, 25e-3);
  EXPECT_DOUBLE_EQ(seen["frame-gap"].first, 0.246);      // the 13th rise: the next comes 100 ms later
  EXPECT_DOUBLE_EQ(seen["frame-gap"].second, 0.1);
  EXPECT_DOUBLE_EQ(seen["end-dwell"].first, 0.346);      // the first of 60 pulses at 2 ms (180°)…
  EXPECT_NEAR(seen["end-dwell"].second, 60 * 20e-3, 1e-9);  // …to the rise that leaves the end zone
  EXPECT_DOUBLE_EQ(j["violations"][0]["measured"].get<double>(), 2.503e-3);
  EXPECT_EQ(j["violations"][0]["line"], 49);  // the "1!" of the 11th pulse
}

TEST_F(Cli, JsonToStdoutReplacesText) {
  auto r = run("check faults.vcd --spec hobby.toml --json -");
  EXPECT_EQ(r.status, 1);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"], "faults.vcd");
  EXPECT_EQ(j["count"], 78);
}

TEST_F(Cli, SeveralFilesInParallelKeepTheirOrder) {
  auto r = run("check sweep.vcd faults.vcd sweep.vcd --spec hobby.toml --json all.json -j 3");
  EXPECT_EQ(r.status, 1);
  auto j = nlohmann::json::parse(file("all.json"));
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0]["verdict"], "pass");
  EXPECT_EQ(j[1]["verdict"], "fail");
  EXPECT_EQ(j[2]["file"], "sweep.vcd");
  EXPECT_NE(r.out.find("3 files: 2 passed, 1 failed"), std::string::npos) << r.out;
}

TEST_F(Cli, PulsesJsonStreamsEveryPulse) {
  auto r = run("measure faults.vcd --pulses --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["pulses"].size(), 78u);
  EXPECT_EQ(j["count"], 78);
  EXPECT_DOUBLE_EQ(j["pulses"][10]["width_s"].get<double>(), 2.503e-3);
  EXPECT_DOUBLE_EQ(j["pulses"][0]["period_s"].get<double>(), 0.02);
  EXPECT_TRUE(j["pulses"][77]["period_s"].is_null());
  EXPECT_EQ(j["signal"], "bench.servo");
}

// Bad input exits 2 with its location; the reports are still written, with
// the files that could be read reported and the others as errors, so CI
// keeps its report exactly when it needs one.
TEST_F(Cli, BadInputExits2WithLocationAndReportsIt) {
  test::write_file("cli/empty.vcd", "");
  test::write_file("cli/trunc.vcd", "$timescale 1 us $end\n$var wire 1 ! a $end\n$enddefinitions $end\n#0 b10");
  test::write_file("cli/back.vcd", "$timescale 1 us $end\n$var wire 1 ! a $end\n$enddefinitions $end\n#9 1!\n#3 0!\n");
  fs::create_directories(dir + "/adir");
  struct Case {
    std::string args, error;
  } cases[] = {
      {"check empty.vcd --spec hobby.toml --json out.json", "empty.vcd: error: empty file: nothing to read"},
      {"check trunc.vcd --spec hobby.toml --json out.json",
       "trunc.vcd:4: error: file ends in the middle of a value change (truncated file?)"},
      {"check back.vcd --spec hobby.toml --json out.json", "back.vcd:5:1: error: time goes backwards: #3 after #9"},
      {"check adir --spec hobby.toml --json out.json", "adir: error: is a directory, not a capture file"},
      {"check missing.vcd --spec hobby.toml --json out.json", "missing.vcd: error: cannot open: No such file or directory"},
      {"check sweep.vcd faults.vcd back.vcd --spec hobby.toml --json out.json", "back.vcd:5:1: error: time goes backwards"},
      {"measure hobby.toml", "hobby.toml:1:1: error: not a capture servoscope can read"},
  };
  for (auto& c : cases) {
    fs::remove(dir + "/out.json");
    auto r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(r.err.rfind(c.error, 0), 0u) << c.args << "\n" << r.err;
    if (c.args.find("--json") == std::string::npos) continue;
    ASSERT_TRUE(fs::exists(dir + "/out.json")) << c.args;
    auto j = nlohmann::json::parse(file("out.json"));
    if (!j.is_array()) j = nlohmann::json::array({j});
    int errors = 0, read = 0;
    for (auto& f : j) {
      if (f["verdict"] == "error") {
        ++errors;
        EXPECT_EQ(f["error"].get<std::string>().rfind(c.error, 0), 0u) << f.dump();
      } else {
        ++read;
        EXPECT_TRUE(f.contains("violation_counts")) << f.dump();
      }
    }
    EXPECT_EQ(errors, 1) << c.args;
    EXPECT_EQ(read, c.args.find("sweep.vcd faults.vcd") != std::string::npos ? 2 : 0) << c.args;
  }
  // JUnit too: the unreadable file is an <error>, the others their testcases
  auto x = run("check sweep.vcd back.vcd --spec hobby.toml --junit out.xml");
  EXPECT_EQ(x.status, 2);
  const std::string xml = file("out.xml");
  EXPECT_NE(xml.find("errors=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<error type=\"input\" message=\"back.vcd:5:1: error: time goes backwards"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<testcase classname=\"sweep.vcd:logic.OC1A\" name=\"pulse-width\""), std::string::npos) << xml;
  for (auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos);
}

TEST_F(Cli, BadSpecExits2WithItsLine) {
  test::write_file("cli/bad.toml", "[pulse]\nmin_ms = 1\nmax_ms = 2\ntolerence_us = 5\n");
  auto r = run("check sweep.vcd --spec bad.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("bad.toml:4:16: error: unknown key 'tolerence_us' in [pulse]", 0), 0u) << r.err;
}

TEST_F(Cli, SignalChoiceErrorsListCandidates) {
  auto r = run("measure sweep.vcd --signal PORTD");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'PORTD' is 8 bits wide; choose one bit, e.g. --signal 'PORTD[0]'"), std::string::npos) << r.err;
  auto n = run("measure sweep.vcd --signal nope");
  EXPECT_EQ(n.status, 2);
  EXPECT_NE(n.err.find("logic.OC1A id:!"), std::string::npos);
  auto b = run("measure sweep.vcd --signal 'PORTD[0]'");
  EXPECT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.out.find("signal logic.PORTD[0]"), std::string::npos);
}

TEST_F(Cli, SignalsListsTheHeader) {
  auto r = run("signals sweep.vcd");
  EXPECT_EQ(r.status, 0);
  golden("signals-sweep.txt", r.out);
}

TEST_F(Cli, UnwritableReportFailsBeforeWork) {
  auto r = run("check sweep.vcd --spec hobby.toml --junit /nonexistent-dir/x.xml");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent-dir/x.xml: error: cannot write"), std::string::npos) << r.err;
  // the plots and the HTML report too, before the analysis (no text report printed)
  for (const char* opt : {"--html /nonexistent-dir/r.html", "--plot /nonexistent-dir/p.svg"}) {
    auto p = run(fmt::format("check sweep.vcd --spec hobby.toml {}", opt));
    EXPECT_EQ(p.status, 2) << opt;
    EXPECT_NE(p.err.find("/nonexistent-dir/"), std::string::npos) << p.err;
    EXPECT_EQ(p.out.find("PASS"), std::string::npos) << opt << ": the analysis ran first\n" << p.out;
  }
}

TEST_F(Cli, LowPolarityMeasuresTheLowTime) {
  auto r = run("measure faults.vcd --polarity low --json -");
  ASSERT_EQ(r.status, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["width_s"]["max"].get<double>(), 0.0985);  // the 100 ms gap less its 1.5 ms pulse
}

// ---- the Para-analyzer and per-state checks --------------------------------

TEST_F(Cli, ParaEvaluatesOnePointWithTheSpecsAction) {
  auto r = run("para 0.7 0.4 --spec " + test::source_path("specs/corridor-robot.toml"));
  EXPECT_EQ(r.status, 0) << r.err;
  golden("para-point.txt", r.out);
  // the figures against the reference table and the spec: Gc = μ − λ,
  // Gct = μ + λ − 1, the table's state, and state 5's 160° on a 1–2 ms servo
  EXPECT_EQ(test::reference_state(700, 400, PA_CONTROL_DEFAULT_VALUE), 5);
  EXPECT_NE(r.out.find("Gc 0.3  Gct 0.1   state 5 "), std::string::npos) << r.out;
  const std::string corridor = test::read_file(test::source_path("specs/corridor-robot.toml"));
  EXPECT_TRUE(test::search(corridor, R"(id = 5[^\[]*angle_deg = 160)")) << "state 5 commands 160° in the spec";
  EXPECT_NE(r.out.find(fmt::format("160°, {:.5f} ms", 1.0 + 160.0 / 180.0)), std::string::npos) << r.out;
  auto j = run("para 0.07 0.57 --json -");
  ASSERT_EQ(j.status, 0);
  auto js = nlohmann::json::parse(j.out);
  EXPECT_EQ(js["state"], 2);  // exactly -0.5: false, not the 0.49999999999999994 of a double
  EXPECT_EQ(js["name"], "false");
  EXPECT_DOUBLE_EQ(js["gc"].get<double>(), -0.5);
}

TEST_F(Cli, ParaGridShowsTheSeedErrata) {
  auto r = run("para --grid 0.01 --chain seed");
  EXPECT_EQ(r.status, 0);
  golden("para-grid-seed.txt", r.out);
  // the counts against the reference table on the same grid: the seed's chain
  // equals the table's for states 1–9 and never reaches 10–12 (errata)
  std::array<int, 13> table{};
  for (int mu = 0; mu <= 1000; mu += 10)
    for (int la = 0; la <= 1000; la += 10) ++table[static_cast<std::size_t>(test::reference_state(mu, la, PA_CONTROL_DEFAULT_VALUE))];
  for (int st = 1; st <= 9; ++st)
    EXPECT_TRUE(test::search(r.out, fmt::format(R"(\n +{} +\S+ +{} )", st, table[static_cast<std::size_t>(st)])))
        << "state " << st << ": the table gives " << table[static_cast<std::size_t>(st)] << "\n" << r.out;
  EXPECT_TRUE(test::search(r.out, fmt::format(R"(none +{} )", table[10] + table[11] + table[12]))) << r.out;
  auto j = nlohmann::json::parse(run("para --grid 0.01 --json -").out);
  EXPECT_EQ(j["points"], 10201);
  EXPECT_EQ(j["none"], 0);
  auto s = nlohmann::json::parse(run("para --grid 0.01 --chain seed --json -").out);
  EXPECT_EQ(s["none"], 1777);
}

TEST_F(Cli, ParaRejectsBadArguments) {
  for (const char* args : {"para", "para 0.5", "para 1.5 0.2", "para 0.1234 0.5", "para 0.5 0.5 --control 0.5,-0.5,0.5",
                           "para 0.5 0.5 --control 2,-0.5,0.5,-0.5", "para --grid 0.03", "para --sensors x.csv"}) {
    auto r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  test::write_file("cli/badcontrol.toml", "[pulse]\nmin_ms = 1\nmax_ms = 2\n[para]\nupper_certainty = 1.5\n");
  auto r = run("para 0.5 0.5 --spec badcontrol.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("badcontrol.toml:5:19: error: para.upper_certainty = 1.5 is outside [-1, 1]", 0), 0u) << r.err;
}

TEST_F(Cli, ParaOverASensorLog) {
  test::write_file("cli/corridor.csv",
                   "time_s,s1,s2,s3,s4,s5,s6\n0.0,300,300,300,300,300,300\n0.5,30,40,50,300,250,200\n"
                   "1.0,300,250,200,30,40,50\n1.5,10,12,15,12,10,11\n");
  auto r = run("para --sensors corridor.csv --spec " + test::source_path("specs/corridor-robot.toml"));
  EXPECT_EQ(r.status, 0) << r.err;
  golden("para-sensors.txt", r.out);
  // each row by the evidence rule of specs/README.md, worked here: per mille
  // floor(1000 (d − 2) / (200 − 2)) clamped, μ = the right side's minimum,
  // λ = 1 − the left side's minimum; then the reference table's state
  auto norm = [](int d) { return std::clamp(1000 * (d - 2) / (200 - 2), 0, 1000); };
  const int rows[][6] = {{300, 300, 300, 300, 300, 300}, {30, 40, 50, 300, 250, 200}, {300, 250, 200, 30, 40, 50},
                         {10, 12, 15, 12, 10, 11}};
  for (const auto& d : rows) {
    const int left = std::min({norm(d[0]), norm(d[1]), norm(d[2])}), right = std::min({norm(d[3]), norm(d[4]), norm(d[5])});
    const int mu = right, la = 1000 - left;
    const int st = test::reference_state(mu, la, PA_CONTROL_DEFAULT_VALUE);
    auto g = [](int pm) { return pm == 0 ? std::string("0") : pm == 1000 ? std::string("1") : fmt::format("{:g}", pm / 1000.0); };
    EXPECT_TRUE(test::search(r.out, fmt::format(R"( {} +{} +\S+ +\S+ +{} )", g(mu), g(la), st))) << "μ " << mu << " λ " << la << " state " << st << "\n" << r.out;
  }
}

TEST_F(Cli, CheckAgainstAStateSignal) {
  // state 1 for 0.6 s, then state 5 whose width never arrives: 1.7 ms instead of 1.889
  std::string v = "$timescale 1 us $end\n$scope module logic $end\n$var wire 1 ! OC1A $end\n"
                  "$var wire 8 \" PORTD $end\n$upscope $end\n$enddefinitions $end\n#0\n0!\nb00000001 \"\n";
  long t = 1000;
  for (int f = 0; f < 60; ++f) {
    if (f == 30) v += fmt::format("#{}\nb00000101 \"\n", t - 500);
    v += fmt::format("#{}\n1!\n#{}\n0!\n", t, t + (f <= 30 ? 1500 : 1700));
    t += 20000;
  }
  test::write_file("cli/states.vcd", v);
  fs::copy_file(test::source_path("specs/corridor-robot.toml"), dir + "/corridor.toml", fs::copy_options::overwrite_existing);
  auto r = run("check states.vcd --spec corridor.toml --state-signal PORTD --json states.json --junit states.xml --max-lines 2");
  EXPECT_EQ(r.status, 1) << r.err;
  golden("check-states.txt", r.out);
  golden("check-states.junit.xml", file("states.xml"));
  auto j = nlohmann::json::parse(file("states.json"));
  EXPECT_EQ(j["violation_counts"]["state-width"], 28);
  EXPECT_EQ(j["violation_counts"]["state-latency"], 1);
  ASSERT_EQ(j["states"].size(), 12u);  // the spec's states; state 0 only when seen
  EXPECT_EQ(j["states"][0]["id"], 1);
  EXPECT_EQ(j["states"][0]["verdict"], "pass");
  EXPECT_EQ(j["states"][4]["id"], 5);
  EXPECT_EQ(j["states"][4]["verdict"], "fail");
  EXPECT_EQ(j["states"][4]["pulses"], 30);
  EXPECT_EQ(j["states"][5]["verdict"], "not seen");
  EXPECT_EQ(j["violations"][0]["state"], 5);
  // the same capture, states inferred from the widths: 1.7 ms fits no state
  auto inf = run("check states.vcd --spec corridor.toml --infer-states --json -");
  EXPECT_EQ(inf.status, 1);
  EXPECT_EQ(nlohmann::json::parse(inf.out)["violation_counts"]["state-width"], 29);
  // a state signal that is not there, and two state sources at once
  auto missing = run("check states.vcd --spec corridor.toml --state-signal PORTB");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("no signal 'PORTB'"), std::string::npos) << missing.err;
  EXPECT_EQ(run("check states.vcd --spec corridor.toml --state-signal PORTD --infer-states").status, 2);
  EXPECT_EQ(run("check states.vcd --spec hobby.toml --infer-states").status, 2);  // no [[state]]
}

// ---- scope CSV ----------------------------------------------------------------

namespace {
// A TDS1002C-EDU export as the seed paper's authors would have saved it: 2500
// points at 10 µs, pulses of `width` every 20 ms, the header beside the data.
std::string tds_csv(double width) {
  std::string s;
  const char* hdr[][2] = {{"Record Length", "2.500000e+03"}, {"Sample Interval", "1.000000e-05"},
                          {"Trigger Point", "0.000000000000e+00"}, {"", ""}, {"", ""}, {"", ""},
                          {"Source", "CH1"}, {"Vertical Units", "V"}, {"Vertical Scale", "2.000000e+00"},
                          {"Vertical Offset", "0.000000e+00"}, {"Horizontal Units", "s"},
                          {"Horizontal Scale", "2.500000e-03"}, {"Pt Fmt", "Y"}, {"Yzero", "0.000000e+00"},
                          {"Probe Atten", "1.000000e+00"}, {"Model Number", "TDS1002C-EDU"},
                          {"Serial Number", "C012345"}, {"Firmware Version", "FV:v24.26"}};
  for (int i = 0; i < 2500; ++i) {
    const double t = i * 10e-6;
    const double ph = std::fmod(t, 20e-3);
    const double v = ph >= 1.003e-3 && ph < 1.003e-3 + width ? 4.96 : 0.08;
    if (i < 18 && hdr[i][0][0]) s += fmt::format("{},{},,", hdr[i][0], hdr[i][1]);
    else s += ",,,";
    s += fmt::format("{:16.12f},{:9.5f},\r\n", t, v);
  }
  return s;
}
}  // namespace

TEST_F(Cli, TdsCsvAtTheSeedPapersFigures) {
  test::write_file("cli/tds-2040.csv", tds_csv(2.040e-3));
  test::write_file("cli/tds-1020.csv", tds_csv(1.020e-3));
  auto m = run("measure tds-2040.csv");
  EXPECT_EQ(m.status, 0) << m.err;
  golden("measure-tds-2040.txt", m.out);
  // the figures against what tds_csv wrote: 2.040 ms pulses every 20 ms,
  // sampled every 10 µs (an edge is found within one sample of the truth)
  auto mj = nlohmann::json::parse(run("measure tds-2040.csv --json -").out);
  EXPECT_EQ(mj["count"], 2);
  EXPECT_NEAR(mj["width_s"]["min"].get<double>(), 2.040e-3, 10e-6);
  EXPECT_NEAR(mj["width_s"]["max"].get<double>(), 2.040e-3, 10e-6);
  EXPECT_NEAR(mj["period_s"]["mean"].get<double>(), 20e-3, 10e-6);
  auto bad = run("check tds-2040.csv --spec hobby.toml --max-lines 1");
  EXPECT_EQ(bad.status, 1);
  golden("check-tds-2040.txt", bad.out);
  auto good = run("check tds-1020.csv --spec hobby.toml --json -");
  EXPECT_EQ(good.status, 0) << good.out;
  auto j = nlohmann::json::parse(good.out);
  EXPECT_EQ(j["format"], "tek-tds");
  EXPECT_DOUBLE_EQ(j["resolution_s"].get<double>(), 1e-5);
  EXPECT_NEAR(j["width_s"]["max"].get<double>(), 1.020e-3, 10e-6);
}

TEST_F(Cli, CsvFormatsAndBadCsv) {
  auto f = run("formats");
  EXPECT_EQ(f.status, 0);
  for (const char* d : {"tek-tds", "tek-mdo", "rigol", "siglent", "keysight", "picoscope", "saleae", "sigrok", "dsview",
                        "generic", "ltspice"})
    EXPECT_NE(f.out.find(d), std::string::npos) << d;
  EXPECT_NE(f.out.find("servoscope generate --to writes: vcd, tek-tds,"), std::string::npos) << f.out;
  test::write_file("cli/back.csv", "time,v\n0.001,0\n0.002,5\n0.0015,0\n");
  auto b = run("measure back.csv");
  EXPECT_EQ(b.status, 2);
  EXPECT_EQ(b.err, "back.csv:4:1: error: time goes backwards\n");
  auto forced = run("measure tds-2040.csv --format keysight");
  EXPECT_EQ(forced.status, 2);
  EXPECT_FALSE(forced.err.empty());
}

// ---- firmware timer traces ---------------------------------------------------

TEST_F(Cli, TimerTraceIsCheckedAndBecomesAVcd) {
  const std::string trace = test::source_path("captures/timer-trace/corridor.txt");
  auto c = run("check " + trace + " --spec " + test::source_path("specs/corridor-robot.toml") +
               " --state-signal PORTD --json -");
  EXPECT_EQ(c.status, 0) << c.err;
  auto j = nlohmann::json::parse(c.out);
  EXPECT_EQ(j["format"], "timer-trace");
  EXPECT_EQ(j["count"], 211);
  EXPECT_DOUBLE_EQ(j["resolution_s"].get<double>(), 62.5e-9);
  auto g = run("generate --from-trace " + trace + " --to vcd -o chip.vcd");
  EXPECT_EQ(g.status, 0) << g.err;
  auto m = nlohmann::json::parse(run("measure chip.vcd --signal OC1A --json -").out);
  EXPECT_EQ(m["count"], 211);
  EXPECT_DOUBLE_EQ(m["width_s"]["max"].get<double>(), j["width_s"]["max"].get<double>());
  EXPECT_DOUBLE_EQ(m["period_s"]["mean"].get<double>(), j["period_s"]["mean"].get<double>());
}

TEST_F(Cli, BadTimerTracesNameTheLine) {
  const std::string head = "# servoscope timer-trace 1\n# clock_hz 16000000\ncycle,register,value\n";
  struct Case {
    std::string text, error;
  } cases[] = {
      {head + "10,TCCR1A,0x82\n5,TCCR1B,0x1a\n", "t.txt:5:1: error: cycle 5 goes back from 10"},
      {head + "0,OCR2A,3\n", "t.txt:4:3: error: unknown register 'OCR2A' (Timer1's, or one named in `# signals`)"},
      {head + "0,TCCR1A,0x182\n", "t.txt:4:10: error: TCCR1A is an 8-bit register: 386 is too large"},
      {"# servoscope timer-trace 1\ncycle,register,value\n", "t.txt:2:1: error: the header has no `# clock_hz` line"},
      {"# servoscope timer-trace 1\n# clock_hz 16000000\n", "t.txt:2: error: timer trace without its `cycle,register,value` header row"},
  };
  for (auto& c : cases) {
    test::write_file("cli/t.txt", c.text);
    auto r = run("measure t.txt");
    EXPECT_EQ(r.status, 2) << c.text;
    EXPECT_EQ(r.err, c.error + "\n");
  }
}

// The generator as a user runs it: each format byte for byte (the layout is
// the instrument's, so it must not drift), read back and checked.
TEST_F(Cli, GenerateEveryFormatGolden) {
  for (const char* to : {"vcd", "tek-tds", "tek-mdo", "rigol", "siglent", "keysight", "picoscope", "generic", "ltspice",
                         "saleae", "sigrok", "dsview", "timer-trace"}) {
    const std::string digital = std::string(to) == "vcd" ? " --state-signal PORTD" : std::string(to) == "timer-trace" ? " --state-signal PORTD" : "";
    const std::string sampled = std::string(to) == "vcd" || std::string(to) == "timer-trace" ? "" : " --sample-interval 500us";
    auto r = run(fmt::format("generate --spec {} --schedule '25ms state=3; 20ms state=7' --to {}{}{} -o gen.out",
                             test::source_path("specs/corridor-robot.toml"), to, digital, sampled));
    ASSERT_EQ(r.status, 0) << to << ": " << r.err;
    EXPECT_NE(r.err.find(fmt::format("({}): 3 pulses over 45.000 ms", to)), std::string::npos) << r.err;
    golden(fmt::format("generate-{}.txt", to), file("gen.out"));
    auto m = run("measure gen.out --json -");
    ASSERT_EQ(m.status, 0) << to << ": " << m.err;
    auto j = nlohmann::json::parse(m.out);
    EXPECT_EQ(j["format"], to);
    EXPECT_EQ(j["count"], 3) << to;
  }
}

TEST_F(Cli, GenerateThenCheckFindsTheScheduledFaults) {
  auto g = run("generate --spec hobby.toml --schedule '1s angle=90; 100ms width=2.5ms; 60ms off; 1.5s angle=180; 0.3s angle=90'"
               " --to tek-tds --noise 0.05 --rise-time 15us -o bad.csv");
  ASSERT_EQ(g.status, 0) << g.err;
  auto c = run("check bad.csv --spec hobby.toml");
  EXPECT_EQ(c.status, 1);
  EXPECT_NE(c.out.find("(7 violations: pulse-width 5, frame-gap 1, end-dwell 1)"), std::string::npos) << c.out;
  ASSERT_EQ(run("generate --spec hobby.toml --schedule '1s angle=90' --to keysight -o good.csv").status, 0);
  EXPECT_EQ(run("check good.csv --spec hobby.toml").status, 0);

  // States on a VCD: the corridor from its sensor log passes every state rule.
  auto s = run(fmt::format("generate --spec {0}/specs/corridor-robot.toml --sensors {0}/captures/simavr/corridor-sensors.csv"
                           " --state-signal PORTD -o corridor.vcd",
                           SERVOSCOPE_SOURCE_DIR));
  ASSERT_EQ(s.status, 0) << s.err;
  auto cs = run(fmt::format("check corridor.vcd --spec {}/specs/corridor-robot.toml --state-signal PORTD --json -", SERVOSCOPE_SOURCE_DIR));
  EXPECT_EQ(cs.status, 0) << cs.out;
  auto j = nlohmann::json::parse(cs.out);
  ASSERT_EQ(j["states"].size(), 12u);
  for (auto& st : j["states"]) {
    EXPECT_GT(st["pulses"].get<int>(), 0) << st["id"];
    EXPECT_EQ(st["verdict"], "pass") << st["id"];
  }
}

TEST_F(Cli, GenerateRefusesWhatItCannotDo) {
  auto bad = run("generate --spec hobby.toml --schedule '1s angle=90; 2x angle=3' -o never.vcd");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--schedule:1:14: error: '2x' is not a duration"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir + "/never.vcd"));
  auto noise = run("generate --spec hobby.toml --schedule '1s angle=90' --to vcd --noise 0.1 -o never.vcd");
  EXPECT_EQ(noise.status, 2);
  EXPECT_NE(noise.err.find("applies to the scope formats only, not --to vcd"), std::string::npos) << noise.err;
  auto fmt_ = run("generate --spec hobby.toml --schedule '1s angle=90' -o never.csv");
  EXPECT_EQ(fmt_.status, 2);
  EXPECT_NE(fmt_.err.find("give the output format"), std::string::npos) << fmt_.err;
  auto state = run("generate --spec hobby.toml --schedule '1s state=2' -o never.vcd");
  EXPECT_EQ(state.status, 2);
  EXPECT_NE(state.err.find("--schedule:1:1: error: state=2 but"), std::string::npos) << state.err;
  auto slow = run("generate --spec hobby.toml --schedule '1s angle=90' --to timer-trace --prescaler 1 -o never.trace");
  EXPECT_EQ(slow.status, 2);
  EXPECT_NE(slow.err.find("Timer1 counts to 65536; pick another prescaler"), std::string::npos) << slow.err;
  auto huge = run("generate --spec hobby.toml --schedule '10s angle=90' --to tek-tds --sample-interval 10ns -o never.csv");
  EXPECT_EQ(huge.status, 2);
  EXPECT_NE(huge.err.find("1000000001 samples is more than a scope records"), std::string::npos) << huge.err;
  EXPECT_FALSE(fs::exists(dir + "/never.csv"));
  auto sim = run("generate --spec hobby.toml --schedule '1s angle=90' --pin iogD_2 -o sim.vcd");
  EXPECT_EQ(sim.status, 0);
  EXPECT_NE(sim.err.find("simavr 1.6 reads VCD times as microseconds: add --clock-hz 1e6"), std::string::npos) << sim.err;
  auto help = run("generate --help");
  EXPECT_EQ(help.status, 0);
  for (const char* s : {"angle=DEG, width=DURATION, state=N", "tek-tds", "timer-trace", "--rise-time", "--seed"})
    EXPECT_NE(help.out.find(s), std::string::npos) << s;
}

// Plots as a user asks for them, and what happens without gnuplot.
TEST_F(Cli, PlotEveryKindAndCheckWithPlotAndHtml) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed";
  const std::string corridor = fmt::format("{0}/captures/simavr/corridor.vcd --spec {0}/specs/corridor-robot.toml "
                                           "--state-signal PORTD --sensors {0}/captures/simavr/corridor-sensors.csv",
                                           SERVOSCOPE_SOURCE_DIR);
  auto p = run("plot " + corridor + " --kind all -o corridor.svg");
  EXPECT_EQ(p.status, 0) << p.err;
  for (const char* k : {"timeline", "histogram", "period", "lattice"}) {
    EXPECT_NE(p.out.find(fmt::format("wrote corridor-{}.svg", k)), std::string::npos) << p.out;
    EXPECT_GT(file(fmt::format("corridor-{}.svg", k)).size(), 1000u) << k;
  }
  EXPECT_EQ(p.out.find("zoom"), std::string::npos);  // a VCD has no samples: zoom is left out of "all"
  auto z = run("plot sweep.vcd --kind zoom -o z.svg");
  EXPECT_EQ(z.status, 2);
  EXPECT_NE(z.err.find("the zoom plot needs a scope capture"), std::string::npos) << z.err;

  // check --plot and --html on a failing scope capture from the generator
  ASSERT_EQ(run("generate --spec hobby.toml --schedule '1s angle=90; 100ms width=2.5ms; 60ms off; 1.5s angle=180; 0.3s angle=90'"
                " --to tek-tds -o F0001CH1.CSV").status, 0);
  auto c = run("check F0001CH1.CSV --spec hobby.toml --plot tds.png --plot-kind timeline,zoom --html report.html");
  EXPECT_EQ(c.status, 1) << c.err;
  EXPECT_NE(c.out.find("plot: tds-timeline.png"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("plot: tds-zoom.png"), std::string::npos) << c.out;
  EXPECT_EQ(file("tds-zoom.png").substr(1, 3), "PNG");
  const std::string html = file("report.html");
  EXPECT_NE(html.find("FAIL — 1 file: 0 passed, 1 failed (pulse-width 5, frame-gap 1, end-dwell 1)"), std::string::npos);
  EXPECT_EQ(std::count(html.begin(), html.end(), '\n') > 50, true);
  for (const char* s : {"pulse-width: 5", "frame-gap: 1", "end-dwell: 1", "50 % reference", "<td>100101</td>"})
    EXPECT_NE(html.find(s), std::string::npos) << s;
  EXPECT_EQ(html.find("<script"), std::string::npos);

  // headless chromium renders it: the DOM holds the verdict and the four figures
  if (std::system("command -v chromium >/dev/null 2>&1") == 0) {
    auto dom = test::temp_dir() / "dom.html";
    const std::string cmd = fmt::format("cd '{}' && timeout 90 chromium --headless --no-sandbox --disable-gpu --dump-dom "
                                        "file://{}/report.html >'{}' 2>/dev/null",
                                        dir, dir, dom.string());
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string d = test::read_file(dom.string());
    EXPECT_NE(d.find("id=\"verdict\">FAIL"), std::string::npos) << d.substr(0, 500);
    std::size_t svgs = 0;
    for (std::size_t at = 0; (at = d.find("<svg", at)) != std::string::npos; ++at) ++svgs;
    EXPECT_EQ(svgs, 4u);  // timeline, histogram, period, zoom; the hobby spec has no states, so no lattice
  }
}

TEST_F(Cli, AMillionPulsesAreReducedBeforeGnuplot) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed";
  // 200 000 pulses (4000 s at 20 ms): the SVG holds at most 2 × 1000 columns, not 200 000 points.
  ASSERT_EQ(run("generate --spec hobby.toml --schedule '2000s angle=45; 2000s angle=135' -o long.vcd").status, 0);
  auto p = run("plot long.vcd --spec hobby.toml -o long.svg");
  EXPECT_EQ(p.status, 0) << p.err;
  const std::string svg = file("long.svg");
  EXPECT_NE(svg.find("min–max per column"), std::string::npos);
  EXPECT_LT(svg.size(), 200'000u);
  EXPECT_NE(svg.find("200000 pulses"), std::string::npos);
}

TEST_F(Cli, NoGnuplotExits2NamingThePackageAndKeepsTheReports) {
  const std::string cmd = fmt::format("cd '{}' && SERVOSCOPE_GNUPLOT=/nonexistent/gnuplot '{}' check sweep.vcd --spec hobby.toml "
                                      "--json ng.json --junit ng.xml --plot ng.svg --html ng.html >ng.out 2>ng.err",
                                      dir, test::binary());
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  EXPECT_NE(file("ng.err").find("gnuplot-nox"), std::string::npos) << file("ng.err");
  EXPECT_NE(file("ng.out").find("1 file: 1 passed, 0 failed"), std::string::npos);  // the text report
  EXPECT_GT(file("ng.json").size(), 100u);
  EXPECT_NE(file("ng.xml").find("failures=\"0\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/ng.svg"));
  EXPECT_FALSE(fs::exists(dir + "/ng.html"));
  const std::string plot = fmt::format("cd '{}' && PATH=/nonexistent '{}' plot sweep.vcd -o x.svg 2>pe.err", dir, test::binary());
  EXPECT_EQ(WEXITSTATUS(std::system(plot.c_str())), 2);
  EXPECT_NE(file("pe.err").find("gnuplot is not installed"), std::string::npos) << file("pe.err");
}

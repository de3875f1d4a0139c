// The generator: schedules, the planned pulse train, and round trips through
// every output format — what servoscope writes, servoscope reads back to the
// pulse, and the violations a schedule puts in are the ones a check finds.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <random>

#include "servoscope/check/analysis.hpp"
#include "servoscope/generate/schedule.hpp"
#include "servoscope/generate/waveform.hpp"
#include "support.hpp"

using namespace servoscope;
namespace test = servoscope::test;

namespace {

constexpr Femtos kMs = 1'000'000'000'000;
constexpr Femtos kUs = 1'000'000'000;

const Spec& hobby() {
  static const Spec s = load_spec(test::source_path("specs/hobby-servo-180.toml"));
  return s;
}
const Spec& corridor() {
  static const Spec s = load_spec(test::source_path("specs/corridor-robot.toml"));
  return s;
}

std::string error_of(const std::string& text) {
  try {
    parse_schedule(text, "--schedule");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Every pulse the reader finds, in femtoseconds.
struct Collect final : PulseListener {
  Timescale ts;
  std::vector<std::pair<Femtos, Femtos>> pulses;  // rise, fall
  void on_start(const std::string&, Timescale t) override { ts = t; }
  void on_pulse(const Pulse& p) override { pulses.push_back({p.rise * ts.fs_per_tick, p.fall * ts.fs_per_tick}); }
};

struct RoundTrip {
  WaveResult written;
  FileResult read;
  std::vector<std::pair<Femtos, Femtos>> pulses;
};

RoundTrip round_trip(const std::string& format, const Schedule& schedule, const Spec& spec, WaveOptions o = {},
                     bool check = false) {
  static int n = 0;
  const std::string path = (test::temp_dir() / fmt::format("gen{}-{}{}", ++n, format, find_wave_format(format)->extension)).string();
  RoundTrip r;
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    r.written = make_wave_writer(format)->write(f, plan_pulses(schedule, spec), o);
    std::fclose(f);
  }
  Collect c;
  AnalysisOptions a;
  a.listener = &c;
  if (check) a.spec = &spec;
  r.read = analyse(path, a);
  r.pulses = std::move(c.pulses);
  return r;
}

// A random schedule of 2..6 segments; widths stay clear of the limits by
// more than a sample so that a verdict never rests on one sample's rounding.
Schedule random_schedule(std::mt19937_64& rng, bool with_states) {
  std::uniform_int_distribution<int> segs(2, 6), kind(0, with_states ? 3 : 2), ms(60, 400);
  std::uniform_real_distribution<double> angle(0, 180);
  Schedule s;
  const int n = segs(rng);
  for (int i = 0; i < n; ++i) {
    Segment g;
    g.duration = ms(rng) * kMs;
    switch (kind(rng)) {
      case 0: g.kind = Segment::Kind::angle; g.angle_deg = angle(rng); break;
      case 1: {
        g.kind = Segment::Kind::width;
        const double w[] = {0.7, 0.9, 1.25, 1.5, 1.75, 2.1, 2.4};
        g.width = femtos_from_seconds(w[std::uniform_int_distribution<int>(0, 6)(rng)] * 1e-3);
        break;
      }
      case 2:
        if (i > 0 && i + 1 < n) {  // a gap inside the capture, not at its ends
          g.kind = Segment::Kind::off;
          g.duration = std::uniform_int_distribution<int>(30, 90)(rng) * kMs;
        } else {
          g.kind = Segment::Kind::angle;
          g.angle_deg = 45;
        }
        break;
      default: g.kind = Segment::Kind::state; g.state = std::uniform_int_distribution<int>(1, 12)(rng); break;
    }
    s.push_back(g);
  }
  return s;
}

}  // namespace

TEST(Schedule, InlineFileAndCsvForms) {
  auto s = parse_schedule("0.5s state=1; 2s angle=180; 100ms width=2.5ms; 60ms off", "--schedule");
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].kind, Segment::Kind::state);
  EXPECT_EQ(s[0].state, 1);
  EXPECT_EQ(s[0].duration, 500 * kMs);
  EXPECT_EQ(s[1].kind, Segment::Kind::angle);
  EXPECT_EQ(s[1].angle_deg, 180);
  EXPECT_EQ(s[2].width, 2500 * kUs);
  EXPECT_EQ(s[3].kind, Segment::Kind::off);
  EXPECT_EQ(s[3].at.col, 48u);

  auto f = parse_schedule("duration,command\n# a sweep\n2s, angle=90deg\n250us,width=1500 us  # a comment; not a segment\n",
                          "sweep.csv");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].angle_deg, 90);
  EXPECT_EQ(f[1].duration, 250 * kUs);
  EXPECT_EQ(f[1].width, 1500 * kUs);
  EXPECT_EQ(f[1].at.line, 4u);
}

TEST(Schedule, ErrorsNameLineAndColumn) {
  EXPECT_EQ(error_of("1s angle=90; 2x angle=3"), "--schedule:1:14: error: '2x' is not a duration such as 0.5s, 100ms or 250us");
  EXPECT_EQ(error_of("1s angle=90\n2s tilt=3"), "--schedule:2:4: error: unknown command 'tilt': use angle=DEG, width=DURATION, state=N or off");
  EXPECT_EQ(error_of("1s state=13"), "--schedule:1:10: error: '13' is not a Para-analyzer state 1..12");
  EXPECT_EQ(error_of("1s width=fast"), "--schedule:1:10: error: 'fast' is not a pulse width such as 1.5ms");
  EXPECT_EQ(error_of("1s"), "--schedule:1:3: error: a duration needs a command: angle=DEG, width=DURATION, state=N or off");
  EXPECT_EQ(error_of("# nothing\n"), "--schedule: error: the schedule has no segments (e.g. '1s angle=90; 1s angle=180')");
  EXPECT_EQ(error_of("0s off"), "--schedule:1:1: error: '0s' is not a duration such as 0.5s, 100ms or 250us");
}

TEST(Schedule, WidthsFromAnglesAndStates) {
  Segment a;
  a.kind = Segment::Kind::angle;
  a.angle_deg = 90;
  EXPECT_EQ(commanded_width(a, hobby()), 1500 * kUs);
  a.angle_deg = 0;
  EXPECT_EQ(commanded_width(a, hobby()), 1000 * kUs);
  a.angle_deg = 200;  // beyond the end: a violation the user asks for
  EXPECT_GT(commanded_width(a, hobby()), 2000 * kUs);
  Segment st;
  st.kind = Segment::Kind::state;
  for (int id = 1; id <= 12; ++id) {
    st.state = id;
    EXPECT_EQ(commanded_width(st, corridor()), corridor().state(id)->width);
  }
  st.at = {"x", 3, 1};
  EXPECT_THROW(commanded_width(st, hobby()), InputError);  // the hobby spec has no [[state]]
}

TEST(PulseTrain, FramesOffSegmentsAndTheEnd) {
  auto t = plan_pulses(parse_schedule("100ms angle=90; 60ms off; 41ms width=1ms", "s"), hobby());
  EXPECT_EQ(t.period, 20 * kMs);
  EXPECT_EQ(t.end, 201 * kMs);
  // frames at 1, 21, …: five in the first segment, none in the gap, two after (the last would end at 202 ms)
  ASSERT_EQ(t.pulses.size(), 7u);
  EXPECT_EQ(t.pulses[0].rise, 1 * kMs);
  EXPECT_EQ(t.pulses[0].width(), 1500 * kUs);
  EXPECT_EQ(t.pulses[4].rise, 81 * kMs);
  EXPECT_EQ(t.pulses[5].rise, 161 * kMs);
  EXPECT_EQ(t.pulses[5].width(), 1 * kMs);
  EXPECT_THROW(plan_pulses(parse_schedule("1s width=25ms", "s"), hobby()), InputError);
}

TEST(PulseTrain, JitterKeepsEdgesInOrder) {
  auto t = plan_pulses(parse_schedule("1s width=1ms", "s"), hobby());
  std::mt19937_64 rng(7);
  add_jitter(t, 800 * kUs, rng);  // absurdly large: edges must still be ordered
  for (std::size_t i = 0; i < t.pulses.size(); ++i) {
    EXPECT_GT(t.pulses[i].fall, t.pulses[i].rise);
    if (i > 0) {
      EXPECT_GT(t.pulses[i].rise, t.pulses[i - 1].fall);
    }
  }
}

// The property: every format, random schedules, every pulse back within the
// format's resolution (exactly for the digital ones).
class EveryFormat : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryFormat, RandomSchedulesReadBackPulseForPulse) {
  const std::string format = GetParam();
  const WaveFormat* f = find_wave_format(format);
  std::mt19937_64 rng(std::hash<std::string>{}(format));
  for (int trial = 0; trial < 4; ++trial) {
    const bool states = trial % 2 == 1;
    const Schedule s = random_schedule(rng, states);
    WaveOptions o;
    o.seed = trial + 1;
    const RoundTrip r = round_trip(format, s, states ? corridor() : hobby(), o);
    const auto& truth = r.written.truth.pulses;
    SCOPED_TRACE(fmt::format("{} trial {}: {} pulses", format, trial, truth.size()));
    ASSERT_EQ(r.pulses.size(), truth.size());
    // Digital formats: the edges the file holds, exactly. Scope formats: each
    // interpolated crossing of an ideal edge within half a sample interval, so
    // a width or period within one, plus the default noise's share (1 % of
    // the amplitude moves a crossing by about 1 % of an interval).
    const Femtos tol = f->analog ? r.written.resolution + r.written.resolution / 20 : 0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
      ASSERT_LE(std::llabs((r.pulses[i].second - r.pulses[i].first) - truth[i].width()), tol) << "pulse " << i;
      if (i > 0) {
        ASSERT_LE(std::llabs((r.pulses[i].first - r.pulses[i - 1].first) - (truth[i].rise - truth[i - 1].rise)), tol)
            << "period " << i;
      }
      if (!f->analog) {
        ASSERT_EQ(r.pulses[i].first, truth[i].rise) << "rise " << i;
      }
    }
  }
}

TEST_P(EveryFormat, TheViolationsTheScheduleAsksForAreFound) {
  // 5 pulses of 2.5 ms, an 80 ms rise-to-rise gap, 1.5 s at the 180° end
  const Schedule s = parse_schedule("1s angle=90; 100ms width=2.5ms; 60ms off; 1.5s angle=180; 0.3s angle=90", "s");
  const RoundTrip r = round_trip(GetParam(), s, hobby(), {}, true);
  EXPECT_EQ(r.read.violations.count(Rule::pulse_width), 5u);
  EXPECT_EQ(r.read.violations.count(Rule::frame_gap), 1u);
  EXPECT_EQ(r.read.violations.count(Rule::end_dwell), 1u);
  EXPECT_EQ(r.read.violations.count(Rule::period), 0u);
  // and a clean schedule passes
  const RoundTrip ok = round_trip(GetParam(), parse_schedule("0.5s angle=0; 0.5s angle=90; 0.9s angle=180", "s"), hobby(), {}, true);
  EXPECT_TRUE(ok.read.passed()) << ok.read.violations.total() << " violations";
}

INSTANTIATE_TEST_SUITE_P(Formats, EveryFormat, ::testing::ValuesIn([] {
                           std::vector<std::string> v;
                           for (const auto& f : wave_formats()) v.emplace_back(f.name);
                           return v;
                         }()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (auto& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(Generate, RandomViolationsAreCountedExactly) {
  // Random schedules on a VCD: the checker's pulse-width and frame-gap counts
  // equal what the truth implies.
  std::mt19937_64 rng(2026);
  const Spec& spec = hobby();
  for (int trial = 0; trial < 20; ++trial) {
    const Schedule s = random_schedule(rng, false);
    const RoundTrip r = round_trip("vcd", s, spec, {}, true);
    const auto& p = r.written.truth.pulses;
    std::uint64_t width = 0, gap = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p[i].width() < spec.pulse_min - spec.tolerance || p[i].width() > spec.pulse_max + spec.tolerance) ++width;
      if (i > 0 && p[i].rise - p[i - 1].rise > spec.max_gap) ++gap;
    }
    EXPECT_EQ(r.read.violations.count(Rule::pulse_width), width) << "trial " << trial;
    EXPECT_EQ(r.read.violations.count(Rule::frame_gap), gap) << "trial " << trial;
  }
}

TEST(Generate, ImpairmentsAreMeasured) {
  // A TDS record with 20 µs rise time and 10 % overshoot: servoscope's 10–90 %
  // rise time and overshoot find what was put in.
  WaveOptions o;
  o.sample_interval = 1 * kUs;
  o.rise_time = 20e-6;
  o.overshoot = 0.10;
  o.ring_hz = 25e3;
  o.noise = 0.005;
  o.vscale = 1;
  const RoundTrip r = round_trip("tek-tds", parse_schedule("200ms angle=90", "s"), hobby(), o);
  ASSERT_EQ(r.pulses.size(), 10u);
  EXPECT_NEAR(r.read.timescale.seconds_f(r.read.rise_time.mean()), 20e-6, 2e-6);
  EXPECT_NEAR(r.read.overshoot_max, 0.10, 0.02);
  for (auto& [rise, fall] : r.pulses) EXPECT_NEAR(static_cast<double>(fall - rise), 1.5e12, 1e9);
  // the levels are the histogram's modes, the reference halfway, the band 10 %
  ASSERT_TRUE(r.read.levels);
  EXPECT_NEAR(r.read.levels->low, 0.0, 0.05);
  EXPECT_NEAR(r.read.levels->high, 5.0, 0.05);
  EXPECT_NEAR(r.read.levels->mid, 2.5, 0.05);
  EXPECT_NEAR(r.read.levels->upper - r.read.levels->lower, 0.5, 0.01);
  EXPECT_FALSE(r.read.levels->given);
  // a DC offset moves the levels, not the widths
  WaveOptions off = o;
  off.offset = 1.5;
  const RoundTrip ro = round_trip("tek-tds", parse_schedule("200ms angle=90", "s"), hobby(), off);
  ASSERT_TRUE(ro.read.levels);
  EXPECT_NEAR(ro.read.levels->low, 1.5, 0.05);
  EXPECT_NEAR(ro.read.levels->high, 6.5, 0.05);
  ASSERT_EQ(ro.pulses.size(), 10u);
  for (auto& [rise, fall] : ro.pulses) EXPECT_NEAR(static_cast<double>(fall - rise), 1.5e12, 1e9);

  // Jitter: widths spread by about √2 σ, and a seed makes the file the same.
  WaveOptions j;
  j.jitter = 5 * kUs;
  const RoundTrip a = round_trip("vcd", parse_schedule("2s angle=90", "s"), hobby(), j);
  const RoundTrip b = round_trip("vcd", parse_schedule("2s angle=90", "s"), hobby(), j);
  EXPECT_NEAR(a.read.timescale.seconds_f(a.read.width.stddev()), 7.07e-6, 2e-6);
  EXPECT_EQ(a.pulses, b.pulses);
}

TEST(Generate, DigitalClockQuantisesTheVcd) {
  WaveOptions o;
  o.clock = 62'500'000;  // 16 MHz
  const RoundTrip r = round_trip("vcd", parse_schedule("100ms width=1.50003ms", "s"), hobby(), o);
  ASSERT_FALSE(r.pulses.empty());
  for (auto& [rise, fall] : r.pulses) {
    EXPECT_EQ(rise % o.clock, 0);
    EXPECT_EQ((fall - rise) % o.clock, 0);
    EXPECT_LE(std::llabs((fall - rise) - 1'500'030'000'000), o.clock / 2);
  }
}

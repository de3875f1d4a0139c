// Scope and logic-analyser CSV: each dialect in its instrument's layout, the
// real captures' reference figures, chunking, and bad input: thirteen
// dialects, each with its layout quoted and read back.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <random>

#include "servoscope/check/analysis.hpp"
#include "servoscope/read/csv_reader.hpp"
#include "servoscope/read/formats.hpp"
#include "support.hpp"

using namespace servoscope;
namespace test = servoscope::test;

namespace {

// A servo-like square wave: `width` high every `period` from 1.003 ms, 5 V.
// The edges fall between samples (3 µs after one), so a crossing
// interpolated halfway between the samples around it is exact to a sample.
double wave(double t, double width, double period) {
  const double ph = std::fmod(t + 10 * period, period);
  return ph >= 0.001003 && ph < 0.001003 + width ? 5.0 : 0.0;
}

struct Gen {
  double dt = 10e-6, t0 = 0, width = 2.040e-3, period = 20e-3;
  int n = 10000;  // 100 ms: 5 pulses
  double t(int i) const { return t0 + i * dt; }
  double v(int i) const { return wave(t(i), width, period); }
};

std::string tek_tds(const Gen& g, bool fft = false) {
  const char* labels[18][2] = {{"Record Length", "2.500000e+03"}, {"Sample Interval", "1.000000e-05"},
                               {"Trigger Point", "0.000000000000e+00"}, {"", ""}, {"", ""}, {"", ""},
                               {"Source", "CH1"}, {"Vertical Units", "V"}, {"Vertical Scale", "2.000000e+00"},
                               {"Vertical Offset", "0.000000e+00"}, {"Horizontal Units", fft ? "Hz" : "s"},
                               {"Horizontal Scale", "5.000000e-03"}, {"Pt Fmt", "Y"}, {"Yzero", "0.000000e+00"},
                               {"Probe Atten", "1.000000e+00"}, {"Model Number", "TDS1002C-EDU"},
                               {"Serial Number", "C012345"}, {"Firmware Version", "FV:v24.26"}};
  std::string s;
  for (int i = 0; i < g.n; ++i) {
    if (i < 18 && labels[i][0][0]) s += fmt::format("{},{},,", labels[i][0], labels[i][1]);
    else s += ",,,";
    s += fmt::format("{:16.12f},{:9.5f},\r\n", g.t(i), g.v(i));
  }
  return s;
}

std::string tek_mdo(const Gen& g) {
  std::string s = fmt::format(
      "Model,MDO4104C\nFirmware Version,1.10\n\nWaveform Type,ANALOG,\nPoint Format,Y,\nHorizontal Units,s,\n"
      "Horizontal Scale,0.0002,\nHorizontal Delay,0.000597,\nSample Interval,{},\nRecord Length,{},\n"
      "Gating,0.0% to 100.0%,\nProbe Attenuation,10,10\nVertical Units,V,V\nVertical Offset,0,0\nVertical Scale,2,2\n"
      "Vertical Position,-3,1.02\n,,\n,,\n,,\nLabel,,\nTIME,CH1,CH2\n",
      g.dt, g.n);
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.4e},{},{}\n", g.t(i), g.v(i), 0.04);  // too few digits: repeats
  return s;
}

std::string rigol(const Gen& g) {
  std::string s = fmt::format("X,CH1,Start,Increment,\nSequence,Volt,{:e},{:e}\n", g.t0, g.dt);
  for (int i = 0; i < g.n; ++i) s += fmt::format("{},{:.2e},\n", i, g.v(i));
  return s;
}
std::string rigol_old(const Gen& g) {
  std::string s = fmt::format("CH1,CH2,Start,Increment,\nVolt,Volt,{:e},{:e}\n", g.t0, g.dt);
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.2e},{:.2e},\n", g.v(i), 0.0);
  return s;
}
std::string rigol_e(const Gen& g) {
  std::string s = "Time,X(CH2),\nSecond,Volt,\n";
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.6e},{:.2e},\n", g.t(i), g.v(i));
  return s;
}
std::string rigol_mso5000(const Gen& g) {
  std::string s = fmt::format("CH1(V),t0 = {}s, tInc = {}s,\n", g.t0, g.dt);
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.3f},\n", g.v(i));
  return s;
}
std::string siglent(const Gen& g) {
  std::string s = fmt::format(
      "Record Length,Analog:{}\nSample Interval,CH1:{:.13f}\nVertical Units,CH1:V\nVertical Scale,CH1:2\n"
      "Vertical Offset,CH1:0\nHorizontal Units,s\nHorizontal Scale,0.005\nModel Number,SDS1202X-E\n"
      "Serial Number,SDS1ECD\nSoftware Version,8.2\n\nSource,CH1\nSecond,Volt\n",
      g.n, g.dt);
  for (int i = 0; i < g.n; ++i) s += fmt::format(" {:.11f},{:.5f}\n", g.t(i), g.v(i));
  return s;
}
std::string siglent_saved(const Gen& g) {
  std::string s = "Source,CH1,CH2\nSecond,Volt,Volt\n";
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.11f},{:.5f},{:.5f}\n", g.t(i), g.v(i), 0.0);
  return s;
}
std::string keysight(const Gen& g) {
  std::string s = "x-axis,1,2\nsecond,Volt,Volt\n";
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:+.6E},{:+.6E},{:+.1E}\n", g.t(i), g.v(i), 0.0);
  return s + fmt::format("{:+.6E},,\n", g.t(g.n));
}
// Rohde & Schwarz RTC1000 / Hameg HMO ("in s,CH1 in V") and RTM/RTB
// ("[s],CH1[V]") as their user manuals' "Waveform file formats" show them:
// CRLF, scientific notation, time from the trigger.
std::string rohde_schwarz(const Gen& g, bool brackets) {
  std::string s = brackets ? "[s],CH1[V]\r\n" : "in s,CH1 in V\r\n";
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.4E},{:.3E}\r\n", g.t(i) - 0.05, g.v(i));
  return s;
}
// Digilent WaveForms' oscilloscope export, .csv (commas) or .txt (tabs), and
// its logic analyser's (0/1, X before the data), as WaveForms writes them.
std::string digilent(const Gen& g, char sep, bool logic = false) {
  std::string s = fmt::format(
      "#Digilent WaveForms {} Acquisition\n#Device Name: Discovery2\n#Serial Number: SN:210321A80B62\n"
      "#Date Time: 2026-04-15 15:36:06.081.000.000\n#Sample rate: 100000Hz\n#Samples: {}\n"
      "#Trigger: Source: Channel 1 Type: Edge Condition: Rising Level: 0 V Hyst.: Auto HoldOff: 0 s\n"
      "#Channel 1: Range: 500 mV/div Offset: 0 V Sample Mode: Average\n\n",
      logic ? "Logic Analyzer" : "Oscilloscope", g.n);
  s += logic ? fmt::format("Time (s){}DIO 0\n", sep) : fmt::format("Time (s){0}Channel 1 (V){0}Channel 2 (V)\n", sep);
  for (int i = 0; i < g.n; ++i) {
    // the time printed with as many digits as it needs, as WaveForms does
    if (logic) s += fmt::format("{:.10g}{}{}\n", g.t(i) - 0.05, sep, i < 3 ? "X" : g.v(i) > 1 ? "1" : "0");
    else s += fmt::format("{:.10g}{}{:.5f}{}{:.5f}\n", g.t(i) - 0.05, sep, g.v(i), sep, 0.01);
  }
  return s;
}
std::string picoscope(const Gen& g, const char* micro = "\xC2\xB5") {
  std::string s = fmt::format("Time,Channel A\n({}s),(mV)\n\n", micro);
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.8f},{:.8f}\n", g.t(i) * 1e6, g.v(i) * 1e3);
  return s;
}
std::string picoscope_comma(const Gen& g) {
  std::string s = "Time;Channel A\n(ms);(V)\n\n";
  for (int i = 0; i < g.n; ++i) {
    std::string row = fmt::format("{:.8f};{:.8f}\n", g.t(i) * 1e3, g.v(i));
    for (auto& c : row)
      if (c == '.') c = ',';
    s += row;
  }
  return s;
}
// logic analysers: change rows
std::string change_rows(const Gen& g, const std::string& header, const char* fmtrow) {
  std::string s = header;
  int last = -1;
  for (int i = 0; i < g.n; ++i) {
    int lv = g.v(i) > 2.5;
    if (lv != last) s += fmt::format(fmt::runtime(fmtrow), g.t(i), lv, 1);
    last = lv;
  }
  return s + fmt::format(fmt::runtime(fmtrow), g.t(g.n - 1), last, 1);
}
std::string sigrok(const Gen& g) {
  std::string s = "; CSV, generated by libsigrok 0.5.2\n; Channels (2/2): D0, D1\n; Samplerate: 100 kHz\nD0,D1\n";
  for (int i = 0; i < g.n; ++i) s += fmt::format("{},0\n", g.v(i) > 2.5 ? 1 : 0);
  return s;
}
std::string generic(const Gen& g) {
  std::string s = "time,servo\n";
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.6e},{:.3e}\n", g.t(i), g.v(i));
  return s;
}
std::string ltspice(const Gen& g) {
  std::string s = "time\tV(n002)\n";
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.9e}\t{:.6e}\n", g.t(i), g.v(i));
  return s;
}
// a time column whose every cell carries its unit ("1003 us"), as the report
// of an Ikalogic ScanaStudio export shows (time '0 ns'); the unit changes from
// row to row here, so that each cell's own is seen to count
std::string time_with_units(const Gen& g) {
  std::string s = "Time,CH1\n";
  const char* units[3] = {"ns", "us", "ms"};
  const double scale[3] = {1e9, 1e6, 1e3};
  for (int i = 0; i < g.n; ++i) s += fmt::format("{:.6f} {},{}\n", g.t(i) * scale[i % 3], units[i % 3], g.v(i) > 2.5 ? 1 : 0);
  return s;
}

struct DialectCase {
  const char* name;
  const char* dialect;
  std::function<std::string(const Gen&)> make;
  double tolerance;  // s: how close the width must be
};

FileResult measure(const std::string& path, const std::string& signal = "") {
  AnalysisOptions o;
  o.signal = signal;
  return analyse(path, o);
}

}  // namespace

class CsvDialects : public ::testing::TestWithParam<DialectCase> {};

TEST_P(CsvDialects, DetectedAndMeasured) {
  const auto& c = GetParam();
  Gen g;
  const std::string path = test::write_file(std::string("dialect-") + c.name + ".csv", c.make(g));
  FileResult r = measure(path);
  EXPECT_EQ(r.format, c.dialect);
  ASSERT_EQ(r.pulses(), 5u);
  EXPECT_NEAR(r.timescale.seconds(r.width.min()), 2.040e-3, c.tolerance);
  EXPECT_NEAR(r.timescale.seconds(r.width.max()), 2.040e-3, c.tolerance);
  EXPECT_NEAR(r.timescale.seconds_f(r.period.mean()), 20e-3, c.tolerance);
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, CsvDialects,
    ::testing::Values(
        DialectCase{"tek_tds", "tek-tds", [](const Gen& g) { return tek_tds(g); }, 10e-6},
        DialectCase{"tek_mdo", "tek-mdo", tek_mdo, 10e-6},
        DialectCase{"rigol", "rigol", rigol, 10e-6},
        DialectCase{"rigol_old", "rigol", rigol_old, 10e-6},
        DialectCase{"rigol_ds1000e", "rigol", rigol_e, 10e-6},
        DialectCase{"rigol_mso5000", "rigol", rigol_mso5000, 10e-6},
        DialectCase{"siglent", "siglent", siglent, 10e-6},
        DialectCase{"siglent_saved", "siglent", siglent_saved, 10e-6},
        DialectCase{"keysight", "keysight", keysight, 10e-6},
        DialectCase{"picoscope_b5", "picoscope", [](const Gen& g) { return picoscope(g); }, 10e-6},
        DialectCase{"picoscope_3bc", "picoscope", [](const Gen& g) { return picoscope(g, "\xCE\xBC"); }, 10e-6},
        DialectCase{"picoscope_comma", "picoscope", picoscope_comma, 10e-6},
        DialectCase{"saleae2", "saleae",
                    [](const Gen& g) { return change_rows(g, "Time [s],Channel 0\n", "{:.9f},{}\n"); }, 1e-9},
        DialectCase{"saleae1", "saleae",
                    [](const Gen& g) { return change_rows(g, "Time[s], Channel 0\n", "{:.15f}, {}\n"); }, 1e-9},
        DialectCase{"dsview", "dsview",
                    [](const Gen& g) {
                      return change_rows(g, "; DSView CSV\n; Sample rate: 100 kHz\nTime(s), SCK\n", "{:.9f}, {}\n");
                    },
                    1e-9},
        DialectCase{"sigrok", "sigrok", sigrok, 1e-9},
        DialectCase{"generic", "generic", generic, 10e-6},
        DialectCase{"ltspice", "ltspice", ltspice, 10e-6},
        DialectCase{"time_with_units", "generic", time_with_units, 10e-6},
        DialectCase{"rohde_schwarz_rtc", "rohde-schwarz", [](const Gen& g) { return rohde_schwarz(g, false); }, 10e-6},
        DialectCase{"rohde_schwarz_rtm", "rohde-schwarz", [](const Gen& g) { return rohde_schwarz(g, true); }, 10e-6},
        DialectCase{"digilent_csv", "digilent", [](const Gen& g) { return digilent(g, ','); }, 10e-6},
        DialectCase{"digilent_txt", "digilent", [](const Gen& g) { return digilent(g, '\t'); }, 10e-6},
        DialectCase{"digilent_logic", "digilent", [](const Gen& g) { return digilent(g, '\t', true); }, 10e-6}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(CsvReader, TdsTwoChannelPcSoftwareLayout) {
  // columns 1–5 are CH1, 7–11 CH2 (here the pulse is on CH2, twice as wide)
  Gen g;
  std::string one = tek_tds(g);
  Gen g2;
  g2.width = 1.5e-3;
  std::string two = tek_tds(g2);
  std::string s;
  std::size_t a = 0, b = 0;
  while (a < one.size()) {
    auto ea = one.find("\r\n", a), eb = two.find("\r\n", b);
    std::string l2 = two.substr(b, eb - b);
    if (auto p = l2.find("CH1"); p != std::string::npos) l2.replace(p, 3, "CH2");
    s += one.substr(a, ea - a) + "," + l2 + "\r\n";
    a = ea + 2;
    b = eb + 2;
  }
  const std::string path = test::write_file("tds-two.csv", s);
  FileResult ch2 = measure(path, "CH2");
  EXPECT_EQ(ch2.format, "tek-tds");
  EXPECT_NEAR(ch2.timescale.seconds(ch2.width.max()), 1.5e-3, 10e-6);
  FileResult ch1 = measure(path, "CH1");
  EXPECT_EQ(ch1.signal, "CH1");
  // no --signal: both look like servo signals, so neither is taken for the user
  try {
    measure(path);
    ADD_FAILURE() << "two servo channels, one chosen";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 channels, 2 of them like a servo signal"), std::string::npos) << e.what();
  }
  EXPECT_NEAR(ch1.timescale.seconds(ch1.width.max()), 2.040e-3, 10e-6);
}

TEST(CsvReader, MdoZeroIndexSetsTheTimeOrigin) {
  Gen g;
  std::string s = tek_mdo(g);
  s.insert(s.find("Record Length"), "Zero Index,100.5\n");
  FileResult r = measure(test::write_file("mdo-zero.csv", s));
  ASSERT_EQ(r.pulses(), 5u);
  // the record starts 100.5 samples of 10 µs before the scope's zero
  EXPECT_EQ(r.start, -1'005'000'000);  // ps
}

TEST(CsvReader, TdsAtTheSeedPapersFiguresMeasuresAndChecks) {
  Spec spec = load_spec(test::source_path("specs/hobby-servo-180.toml"));
  for (double width : {2.040e-3, 1.020e-3}) {
    Gen g;
    g.width = width;
    const std::string path = test::write_file(fmt::format("tds-{}.csv", width), tek_tds(g));
    AnalysisOptions o;
    o.spec = &spec;
    FileResult r = analyse(path, o);
    EXPECT_NEAR(r.timescale.seconds(r.width.max()), width, 10e-6);
    EXPECT_EQ(r.resolution, femtos_from_seconds(10e-6));
    // 2.040 ms is beyond 2.0 ms + 20 µs: fails; 1.020 ms passes
    EXPECT_EQ(r.violations.count(Rule::pulse_width), width > 2e-3 ? 5u : 0u) << width;
  }
}

TEST(CsvReader, EveryChunkSizeGivesTheSamePulses) {
  Gen g;
  g.n = 3000;
  for (auto text : {keysight(g), tek_tds(g), picoscope_comma(g)}) {
    auto run = [&](std::size_t chunk) {
      struct Sink final : CaptureSink {
        std::string out;
        std::vector<Probe> on_header(const CaptureHeader&) override { return {Probe{0, -1}}; }
        void on_value(std::size_t, Tick t, Value v, std::uint32_t line) override {
          out += fmt::format("{}={}:{} ", t, v.bits, line);
        }
        void on_start(Tick) override {}
        void on_end(Tick s, Tick e) override { out += fmt::format("end {} {}", s, e); }
      } sink;
      Warnings w;
      auto reader = make_reader(detect_format("t.csv", text), "t.csv", sink, w);
      for (std::size_t i = 0; i < text.size(); i += chunk) reader->feed(std::string_view(text).substr(i, chunk));
      reader->finish();
      return sink.out;
    };
    const std::string whole = run(text.size());
    EXPECT_EQ(run(1), whole);
    EXPECT_EQ(run(777), whole);
  }
}

// The hot path (time,value rows scanned in one pass, SWAR digits) must read
// exactly what the general path reads. Quoting the time field sends every
// row through the general path, so the two files must give the same edges,
// for numbers written every way instruments write them, cut at every chunk.
TEST(CsvReader, FastRowsReadExactlyWhatTheGeneralPathReads) {
  std::mt19937_64 rng(181);
  const char* time_formats[] = {"{:.6e}", "{:.9e}", "{:+.4E}", "{:.12f}", "{:.7f}", "{}", "{:.3e}", "{:.15f}"};
  const char* value_formats[] = {"{:.4e}", "{:.2f}", "{:+.6E}", "{}", "{:.11f}", "{:.1e}", "{:.0f}", " {:.5f}"};
  for (int trial = 0; trial < 12; ++trial) {
    std::string fast = "time,v,extra\n", general = fast;
    const int tf = static_cast<int>(rng() % 8), vf = static_cast<int>(rng() % 8);
    const bool crlf = rng() % 2, trailing = rng() % 2;
    std::normal_distribution<double> noise(0, 0.08);
    for (int i = 0; i < 4000; ++i) {
      const double t = -1e-3 + i * 2.5e-6;
      const double v = (i % 800 > 100 && i % 800 < 700 ? 3.3 : 0.0) + noise(rng);
      const std::string ts = fmt::format(fmt::runtime(time_formats[tf]), t), vs = fmt::format(fmt::runtime(value_formats[vf]), v);
      const std::string rest = std::string(trailing ? ",7," : "") + (crlf ? "\r\n" : "\n");
      fast += ts + "," + vs + rest;
      general += "\"" + ts + "\"," + vs + rest;
    }
    auto edges = [](const std::string& text, std::size_t chunk) {
      struct Sink final : CaptureSink {
        std::string out;
        std::vector<Probe> on_header(const CaptureHeader&) override { return {Probe{0, -1}}; }
        void on_value(std::size_t, Tick t, Value v, std::uint32_t line) override { out += fmt::format("{}={}:{} ", t, v.bits, line); }
        void on_start(Tick t) override { out += fmt::format("start {} ", t); }
        void on_end(Tick s, Tick e) override { out += fmt::format("end {} {}", s, e); }
      } sink;
      Warnings w;
      auto reader = make_reader("generic", "t.csv", sink, w);
      for (std::size_t i = 0; i < text.size(); i += chunk) reader->feed(std::string_view(text).substr(i, chunk));
      reader->finish();
      return sink.out;
    };
    const std::string want = edges(general, general.size());
    SCOPED_TRACE(fmt::format("time {} value {} crlf {} trailing {}", time_formats[tf], value_formats[vf], crlf, trailing));
    EXPECT_GT(std::count(want.begin(), want.end(), '='), 8);  // edges were found
    EXPECT_EQ(edges(fast, fast.size()), want);
    EXPECT_EQ(edges(fast, 1 + rng() % 97), want);
    EXPECT_EQ(edges(fast, 4096), want);
  }
}

TEST(CsvReader, LevelsHysteresisAndGlitches) {
  // noisy levels: ±0.3 V of noise around 0 and 5 V makes no extra edges
  std::string s = "time,v\n";
  unsigned seed = 7;
  auto noise = [&] { return ((seed = seed * 1103515245 + 12345) >> 16 & 0x7fff) / 32767.0 * 0.6 - 0.3; };
  for (int i = 0; i < 4000; ++i) {
    const double t = i * 10e-6;
    double v = wave(t, 1.5e-3, 20e-3) + noise();
    if (i == 3000) v = 5;  // a one-sample glitch
    s += fmt::format("{:.6e},{:.4f}\n", t, v);
  }
  const std::string path = test::write_file("noisy.csv", s);
  FileResult r = measure(path);
  EXPECT_EQ(r.pulses(), 2u + 1u);  // two pulses, and the glitch
  AnalysisOptions o;
  o.analog.min_width = femtos_from_seconds(50e-6);
  FileResult f = analyse(path, o);
  EXPECT_EQ(f.pulses(), 2u);
  EXPECT_NEAR(f.timescale.seconds(f.width.max()), 1.5e-3, 10e-6);
  o.analog.levels = std::make_pair(0.0, 5.0);
  o.analog.mid = 0.2;
  EXPECT_EQ(analyse(path, o).pulses(), 2u);
}

TEST(CsvReader, BadInputNamesTheLine) {
  Gen g;
  g.n = 50;
  auto error = [](const std::string& name, const std::string& text, const std::string& format = "") {
    const std::string p = test::write_file(name, text);
    try {
      AnalysisOptions o;
      o.format = format;
      analyse(p, o);
    } catch (const InputError& e) {
      return std::string(e.what()).substr(p.size());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("fft.csv", tek_tds(g, true)),
            ":1: error: this is an FFT/MATH export (Horizontal Units Hz), not a time record: save the channel's waveform instead");
  EXPECT_EQ(error("empty.csv", ""), ": error: empty file: nothing to read");
  EXPECT_EQ(error("text.csv", "hello, this is a letter\nnot a capture\n").substr(0, 50),
            ":1:1: error: not a capture servoscope can read (no");
  EXPECT_EQ(error("back.csv", "time,v\n0.001,1\n0.002,0\n0.0015,1\n"), ":4:1: error: time goes backwards");
  EXPECT_EQ(error("nan.csv", "time,v\n0.001,1\n0.002,abc\n"), ":3:7: error: 'abc' is not a number");
  EXPECT_EQ(error("short.csv", "time,a,b\n0.001,1,2\n0.002\n", "generic"),
            ":3: error: 1 fields where 3 are needed (a truncated row?)");  // no --signal: every channel scanned
  EXPECT_EQ(error("headeronly.csv", "x-axis,1\nsecond,Volt\n"), ":2: error: no data rows after the header");
  EXPECT_EQ(error("rs-fft.csv", "in Hz,FFT in dBm\r\n0.000000E+00,1.03746E+01\r\n"),
            ":1: error: an FFT export (in Hz), not a time record: save the waveform, not the spectrum");
}

// ---- real captures ---------------------------------------------------------

#define REQUIRE_REAL_CAPTURES() \
  if (test::real_captures().empty()) GTEST_SKIP() << "../shared/real-captures is absent"

TEST(RealCsv, AgilentProbeCompensationAt1199998Hz) {
  REQUIRE_REAL_CAPTURES();
  FileResult r = measure(test::real_captures() + "/agilent-mso7034a/scope_16_1.csv");
  EXPECT_EQ(r.format, "keysight");
  ASSERT_EQ(r.period.count(), 2u);
  const double hz = 1.0 / r.timescale.seconds_f(r.period.mean());
  EXPECT_NEAR(hz, 1199.998, 1199.998 * 0.001);
}

TEST(RealCsv, AgilentEmptyLastRowIsSkippedWithAWarning) {
  REQUIRE_REAL_CAPTURES();
  FileResult r = measure(test::real_captures() + "/agilent-mso7034a/scope_3.csv", "1");
  ASSERT_EQ(r.warnings.list().size(), 1u);
  EXPECT_EQ(r.warnings.list()[0].at.line, 1002u);
  EXPECT_EQ(r.warnings.list()[0].message, "empty value: row skipped");
}

TEST(RealCsv, TektronixMdoI2cClock) {
  REQUIRE_REAL_CAPTURES();
  FileResult r = measure(test::real_captures() + "/tektronix-mdo4104c/RTC.csv", "CH2");
  EXPECT_EQ(r.format, "tek-mdo");
  EXPECT_EQ(r.pulses(), 91u);
  EXPECT_NEAR(r.timescale.seconds(r.period.min()), 9.995e-6, 20e-9);
  EXPECT_NEAR(r.timescale.seconds(r.width.min()), 5.025e-6, 20e-9);
  FileResult by_number = measure(test::real_captures() + "/tektronix-mdo4104c/RTC.csv", "2");
  EXPECT_EQ(by_number.signal, "CH2");
}

// Plots: the reduction that keeps a million pulses to a few thousand points,
// the data the plots are drawn from, and real gnuplot output — valid SVG, PNG
// and PDF files whose labels name the rules, states and limits that matter.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "servoscope/plot/plot.hpp"
#include "servoscope/report/report_html.hpp"
#include "support.hpp"

using namespace servoscope;
namespace test = servoscope::test;

namespace {

bool have_gnuplot() {
  try {
    find_gnuplot();
    return true;
  } catch (const PlotError&) {
    return false;
  }
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = 0; (p = s.find(what, p)) != std::string::npos; p += what.size()) ++n;
  return n;
}

// Parses `path` as XML with Python's expat-based parser; "" when it parses.
std::string xml_error(const std::string& path) {
  const std::string out = (test::temp_dir() / "xml.err").string();
  const std::string cmd = "/usr/bin/python3 -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' '" + path + "' 2>'" + out + "'";
  return std::system(cmd.c_str()) == 0 ? "" : test::read_file(out);
}

struct Checked {
  Spec spec;
  FileResult result;
  std::unique_ptr<PlotRecorder> rec;
};

Checked check(const std::string& capture, const std::string& spec, const std::string& state_signal = "") {
  Checked c;
  c.spec = load_spec(test::source_path(spec));
  c.rec = std::make_unique<PlotRecorder>(&c.spec);
  AnalysisOptions a;
  a.spec = &c.spec;
  a.listener = c.rec.get();
  a.state_signal = state_signal;
  c.result = analyse(test::source_path(capture), a);
  return c;
}

PlotContext context(const FileResult* r, const PlotRecorder* rec, const Spec* spec) {
  PlotContext c;
  c.result = r;
  c.recorder = rec;
  c.spec = spec;
  return c;
}

}  // namespace

TEST(MinMaxSeries, NeverMoreThanTwiceTheColumnsAndNothingLost) {
  std::mt19937_64 rng(5);
  for (std::size_t n : {10u, 999u, 5000u, 1'000'000u}) {
    MinMaxSeries s(500);
    std::normal_distribution<double> y(1.5e-3, 1e-4);
    double lo = 1e9, hi = -1e9, sum = 0;
    Tick t = 0;
    for (std::size_t i = 0; i < n; ++i) {
      t += 20'000 + static_cast<Tick>(rng() % 7);
      const double v = y(rng);
      lo = std::min(lo, v), hi = std::max(hi, v), sum += v;
      s.add(t, v);
    }
    EXPECT_LE(s.bins().size(), 1000u) << n;
    double blo = 1e9, bhi = -1e9, bsum = 0;
    std::uint64_t bn = 0;
    for (const auto& b : s.bins()) {
      if (!b.n) continue;
      blo = std::min(blo, b.min), bhi = std::max(bhi, b.max), bsum += b.sum, bn += b.n;
    }
    EXPECT_EQ(bn, n);
    EXPECT_EQ(blo, lo);  // the extremes survive the reduction exactly
    EXPECT_EQ(bhi, hi);
    EXPECT_NEAR(bsum, sum, 1e-9 * static_cast<double>(n));
    if (n <= 500) {  // short series: a point a bin
      for (const auto& b : s.bins()) EXPECT_LE(b.n, 1u);
    } else {
      EXPECT_GE(s.bins().size(), 500u);
    }
  }
}

TEST(PlotRecorder, StateSegmentsAndHistogram) {
  auto c = check("captures/simavr/corridor.vcd", "specs/corridor-robot.toml", "PORTD");
  const PlotRecorder& r = *c.rec;
  EXPECT_TRUE(r.states_known);
  EXPECT_EQ(r.widths.count(), c.result.pulses());
  // the scripted corridor visits 15 state segments (state 1 three times)
  ASSERT_GE(r.segments.size(), 12u);
  std::set<int> seen;
  std::uint64_t pulses = 0;
  for (const auto& s : r.segments) seen.insert(s.state), pulses += s.pulses;
  for (int st = 1; st <= 12; ++st) EXPECT_TRUE(seen.count(st)) << st;
  EXPECT_EQ(pulses, c.result.pulses());
  std::uint64_t in_hist = 0;
  for (int st = 0; st <= 12; ++st)
    for (auto v : r.histogram.counts[static_cast<std::size_t>(st)]) in_hist += v;
  EXPECT_EQ(in_hist, c.result.pulses());  // every width within the range drawn
}

TEST(Plot, SvgTimelineNamesStatesLimitsAndAngles) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  auto c = check("captures/simavr/corridor.vcd", "specs/corridor-robot.toml", "PORTD");
  PlotContext pc = context(&c.result, c.rec.get(), &c.spec);
  const std::string out = (test::temp_dir() / "corridor-timeline.svg").string();
  render_plot(PlotKind::timeline, pc, out);
  EXPECT_EQ(xml_error(out), "");
  const std::string svg = test::read_file(out);
  EXPECT_NE(svg.find("spec 1 ms … 2 ms ± 20 µs"), std::string::npos);
  EXPECT_NE(svg.find("angle (°)"), std::string::npos);
  EXPECT_NE(svg.find("211 pulses, pass"), std::string::npos);
  for (int st = 1; st <= 12; ++st) EXPECT_NE(svg.find(fmt::format(">{}</text>", st)), std::string::npos) << "state " << st;
}

TEST(Plot, ViolationsAreLabelledWithTheirRules) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  auto c = check("captures/simavr/sweep.vcd", "specs/hobby-servo-180.toml");
  // the sweep passes; the same file against a tighter spec fails on width and dwell
  const std::string tight = test::write_file("tight.toml",
                                             "[pulse]\nmin_ms = 1.1\nmax_ms = 1.9\ntolerance_us = 5\n[period]\nmin_ms = 18\nmax_ms = 22\n"
                                             "[end_angle]\nzone_deg = 10\nmax_dwell_s = 0.05\n");
  Spec spec = load_spec(tight);
  PlotRecorder rec(&spec);
  AnalysisOptions a;
  a.spec = &spec;
  a.listener = &rec;
  FileResult r = analyse(test::source_path("captures/simavr/sweep.vcd"), a);
  ASSERT_GT(r.violations.count(Rule::pulse_width), 0u);
  ASSERT_GT(r.violations.count(Rule::end_dwell), 0u);
  PlotContext pc = context(&r, &rec, &spec);
  const std::string out = (test::temp_dir() / "sweep-tight.svg").string();
  render_plot(PlotKind::timeline, pc, out);
  EXPECT_EQ(xml_error(out), "");
  const std::string svg = test::read_file(out);
  EXPECT_NE(svg.find(fmt::format("pulse-width: {}", r.violations.count(Rule::pulse_width))), std::string::npos);
  EXPECT_NE(svg.find(fmt::format("end-dwell: {}", r.violations.count(Rule::end_dwell))), std::string::npos);
  EXPECT_GT(count(svg, ">pulse-width</text>"), 0u);
  EXPECT_NE(svg.find("end-dwell "), std::string::npos);  // a span's label with its duration
  (void)c;
}

TEST(Plot, PngPdfAndEveryKind) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  auto c = check("captures/simavr/corridor.vcd", "specs/corridor-robot.toml", "PORTD");
  PlotContext pc = context(&c.result, c.rec.get(), &c.spec);
  const std::string png = (test::temp_dir() / "h.png").string();
  render_plot(PlotKind::histogram, pc, png);
  const std::string p = test::read_file(png);
  ASSERT_GT(p.size(), 24u);
  EXPECT_EQ(p.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(p[at])) << 24) | (static_cast<unsigned char>(p[at + 1]) << 16) |
           (static_cast<unsigned char>(p[at + 2]) << 8) | static_cast<unsigned char>(p[at + 3]);
  };
  EXPECT_EQ(p.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), 1000u);  // the size asked for
  EXPECT_EQ(be32(20), 480u);
  const std::string pdf = (test::temp_dir() / "p.pdf").string();
  render_plot(PlotKind::period, pc, pdf);
  EXPECT_EQ(test::read_file(pdf).substr(0, 5), "%PDF-");
  const std::string lat = (test::temp_dir() / "lattice.svg").string();
  render_plot(PlotKind::lattice, pc, lat);
  EXPECT_EQ(xml_error(lat), "");
  const std::string l = test::read_file(lat);
  for (const char* label : {"1 V", "2 F", "3 ⊤", "4 ⊥", "5 QV→⊤", "12 Q⊤→F", "C1 = 0.5"})
    EXPECT_NE(l.find(label), std::string::npos) << label;
  EXPECT_THROW(render_plot(PlotKind::timeline, pc, (test::temp_dir() / "x.gif").string()), PlotError);
  EXPECT_THROW(render_plot(PlotKind::zoom, pc, (test::temp_dir() / "z.svg").string()), PlotError);  // no zoom data
}

TEST(Plot, ZoomShowsLevelsReferenceAndCrossings) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  // A TDS file at the seed paper's 2.040 ms, from the generator.
  const std::string csv = (test::temp_dir() / "tds.csv").string();
  const std::string gen = fmt::format("'{}' generate --spec '{}' --schedule '100ms width=2.04ms' --to tek-tds --rise-time 30us "
                                      "-o '{}' 2>/dev/null",
                                      test::binary(), test::source_path("specs/hobby-servo-180.toml"), csv);
  ASSERT_EQ(std::system(gen.c_str()), 0);
  Spec spec = load_spec(test::source_path("specs/hobby-servo-180.toml"));
  PlotRecorder rec(&spec);
  AnalysisOptions a;
  a.spec = &spec;
  a.listener = &rec;
  FileResult r = analyse(csv, a);
  PulseZoom z = zoom_on_pulse(csv, a, r, rec.first_pulse.rise, rec.first_pulse.fall);
  EXPECT_NEAR(z.high - z.low, 5.0, 0.1);
  ASSERT_EQ(z.crossings.size(), 2u);
  EXPECT_NEAR(r.timescale.seconds(z.crossings[1].first - z.crossings[0].first), 2.04e-3, 10e-6);
  PlotContext pc = context(&r, &rec, &spec);
  pc.zoom = &z;
  const std::string out = (test::temp_dir() / "zoom.svg").string();
  render_plot(PlotKind::zoom, pc, out);
  EXPECT_EQ(xml_error(out), "");
  const std::string svg = test::read_file(out);
  for (const char* label : {"50 % reference", "hysteresis", "high ", "low ", "rise ", "fall ", "width 2.04"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  // a VCD has no samples to zoom on
  FileResult v = analyse(test::source_path("captures/simavr/sweep.vcd"), AnalysisOptions{});
  EXPECT_THROW(zoom_on_pulse(test::source_path("captures/simavr/sweep.vcd"), AnalysisOptions{}, v, 0, 100), InputError);
}

TEST(Plot, CapturesWithoutPulsesOrPeriodsStillPlot) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  Spec spec = load_spec(test::source_path("specs/hobby-servo-180.toml"));
  for (const std::string& text : {std::string("time,v\n0,0\n1e-3,0\n2e-3,0\n"),  // a flat line: no pulse
                                 std::string("time,v\n0,0\n1e-3,5\n2.5e-3,0\n3e-3,0\n")}) {  // one pulse: no period
    const std::string csv = test::write_file("few.csv", text);
    PlotRecorder rec(&spec);
    AnalysisOptions a;
    a.spec = &spec;
    a.listener = &rec;
    FileResult r = analyse(csv, a);
    PlotContext pc = context(&r, &rec, &spec);
    for (PlotKind k : {PlotKind::timeline, PlotKind::histogram, PlotKind::period}) {
      const std::string out = (test::temp_dir() / fmt::format("few-{}.svg", plot_kind_name(k))).string();
      EXPECT_NO_THROW(render_plot(k, pc, out)) << plot_kind_name(k) << " with " << r.pulses() << " pulses";
      EXPECT_EQ(xml_error(out), "");
    }
  }
}

TEST(Plot, MissingGnuplotIsAPlotErrorNamingThePackage) {
  ::setenv("SERVOSCOPE_GNUPLOT", "/nonexistent/gnuplot", 1);
  try {
    find_gnuplot();
    ADD_FAILURE() << "no error";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
  ::unsetenv("SERVOSCOPE_GNUPLOT");
}

// The page around the figures, byte for byte (figures are gnuplot's and are
// checked above): regenerate with SERVOSCOPE_UPDATE_GOLDEN=1.
TEST(HtmlReport, GoldenPageForAFailingCapture) {
  const std::string tight = test::write_file("tight-html.toml",
                                             "name = \"tight\"\n[pulse]\nmin_ms = 1.1\nmax_ms = 1.9\ntolerance_us = 5\n"
                                             "[period]\nmin_ms = 18\nmax_ms = 22\n[end_angle]\nzone_deg = 10\nmax_dwell_s = 0.05\n");
  Spec spec = load_spec(tight);
  spec.path = "tight.toml";  // the temporary directory's name is not part of the page
  AnalysisOptions a;
  a.spec = &spec;
  std::vector<FileOutcome> outcomes(1);
  outcomes[0].file = "captures/simavr/sweep.vcd";
  outcomes[0].result = analyse(test::source_path("captures/simavr/sweep.vcd"), a);
  outcomes[0].result->file = "captures/simavr/sweep.vcd";
  std::ostringstream page;
  write_html_report(page, outcomes, spec, {}, {}, 20);
  const std::string path = test::source_path("tests/golden/report-sweep-tight.html");
  if (std::getenv("SERVOSCOPE_UPDATE_GOLDEN")) {
    std::ofstream(path, std::ios::binary) << page.str();
    return;
  }
  EXPECT_EQ(page.str(), test::read_file(path)) << "HTML differs from " << path;
}

TEST(HtmlReport, SelfContainedWithTablesAndFigures) {
  auto c = check("captures/simavr/corridor.vcd", "specs/corridor-robot.toml", "PORTD");
  std::vector<FileOutcome> outcomes(1);
  outcomes[0].file = c.result.file;
  outcomes[0].result = c.result;
  const std::string fake_svg =
      "<?xml version=\"1.0\"?>\n<svg xmlns='http://www.w3.org/2000/svg'><defs><g id='gpDot'/></defs><use xlink:href='#gpDot'/></svg>";
  std::ostringstream page;
  write_html_report(page, outcomes, c.spec, {{{"timeline", fake_svg, "timeline"}}}, {{"lattice", fake_svg, "lattice"}});
  const std::string h = page.str();
  EXPECT_EQ(h.substr(0, 15), "<!DOCTYPE html>");
  EXPECT_NE(h.find("PASS — 1 file: 1 passed, 0 failed"), std::string::npos);
  EXPECT_EQ(count(h, "<svg"), 2u);
  EXPECT_EQ(h.find("<?xml"), std::string::npos);
  EXPECT_NE(h.find("id='f1-gpDot'"), std::string::npos);  // ids made unique per figure
  EXPECT_NE(h.find("href='#f2-gpDot'"), std::string::npos);
  EXPECT_EQ(h.find("http://www.w3.org/2000/svg'><defs><g id='gpDot'"), std::string::npos);
  EXPECT_EQ(h.find("<script"), std::string::npos);
  EXPECT_EQ(h.find("src=\"http"), std::string::npos);  // nothing fetched
  EXPECT_NE(h.find("Q⊤→F"), std::string::npos);       // the state table
  EXPECT_NE(h.find("register-mismatch"), std::string::npos);
}

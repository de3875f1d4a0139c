#include "servoscope/plot/plot.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gnuplot-iostream.h>
#include <sstream>
#include <tuple>

#include "servoscope/para/para.hpp"
#include "servoscope/read/sensor_log.hpp"

namespace servoscope {

namespace {

namespace fs = std::filesystem;

// Twelve distinguishable state colours (ColorBrewer "Paired"); 0 = no state.
constexpr std::array<const char*, 13> kStateColour{"#bbbbbb", "#1f78b4", "#e31a1c", "#33a02c", "#ff7f00",
                                                   "#6a3d9a", "#b15928", "#a6cee3", "#fb9a99", "#b2df8a",
                                                   "#fdbf6f", "#cab2d6", "#d4b000"};
constexpr const char* kDataColour = "#1f4e9a";
constexpr const char* kViolationColour = "#d62728";

// A gnuplot double-quoted string (enhanced text is off, so only \ and " matter).
std::string q(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string terminal_for(const std::string& out, int w, int h) {
  const std::string ext = fs::path(out).extension().string();
  if (ext == ".svg") return fmt::format("set terminal svg size {},{} dynamic font 'DejaVu Sans,11' background rgb 'white'", w, h);
  if (ext == ".png") return fmt::format("set terminal pngcairo size {},{} font 'DejaVu Sans,10' background rgb 'white'", w, h);
  if (ext == ".pdf") return fmt::format("set terminal pdfcairo size {:.2f}in,{:.2f}in font 'DejaVu Sans,9'", w / 100.0, h / 100.0);
  throw PlotError(fmt::format("{}: a plot is written as .svg, .png or .pdf", out));
}

bool executable(const std::string& p) { return ::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p); }

// Where a bin sits on the time axis: its one point, or its middle.
double bin_time(const MinMaxSeries& s, std::size_t k, const MinMaxSeries::Bin& b, const Timescale& ts) {
  if (b.n == 1) return ts.seconds(b.first);
  return ts.seconds(s.origin()) + (static_cast<double>(k) + 0.5) * ts.seconds_f(static_cast<double>(s.bin_width()));
}

// A series' non-empty bins as rows of time, mean, min, max (× scale, less
// offset), with a blank row where empty bins interrupt the series, so that
// lines and envelopes do not bridge a lost signal.
std::vector<std::vector<double>> gapped_rows(const MinMaxSeries& s, const Timescale& ts, double scale, double offset) {
  std::vector<std::vector<double>> rows;
  const auto& bins = s.bins();
  bool gap = false;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const auto& b = bins[k];
    if (b.n == 0) {
      gap = !rows.empty();
      continue;
    }
    if (gap) rows.emplace_back();
    gap = false;
    rows.push_back({bin_time(s, k, b, ts), (b.mean() - offset) * scale, (b.min - offset) * scale, (b.max - offset) * scale});
  }
  return rows;
}

double ms(Femtos f) { return static_cast<double>(f) / 1e12; }

std::string duration_text(double s) { return format_duration(s, 1e-9, 0); }
// Four or five significant digits, for labels: "1.5 s", "2.503 ms".
std::string short_duration(double s) { return format_duration(s, s * 1e-4, 0); }

// A gnuplot script: commands, and after each plot command the rows of its
// '-' files, each block ended by 'e'.
class Script {
 public:
  explicit Script(const std::string& out, int w, int h) : out_(out) {
    cmd_ << terminal_for(out, w, h) << "\nset termoption noenhanced\nset encoding utf8\nset output " << q(out) << "\n";
  }
  std::ostringstream& cmd() { return cmd_; }
  // Rows for the next plot command's next '-'.
  template <class Rows>
  void data(const Rows& rows) {
    std::ostringstream s;
    s.precision(10);
    for (const auto& r : rows) {
      if constexpr (requires { r.begin(); }) {
        for (const auto& v : r) s << v << ' ';
      } else {
        std::apply([&](const auto&... v) { ((s << v << ' '), ...); }, r);
      }
      s << '\n';
    }
    pending_.push_back(s.str());
  }
  // The plot command, then the data given for it.
  void plot(const std::string& command) {
    cmd_ << command << "\n";
    for (const auto& b : pending_) cmd_ << b << "e\n";
    pending_.clear();
  }
  void run();

 private:
  std::string out_;
  std::ostringstream cmd_;
  std::vector<std::string> pending_;
};

void Script::run() {
  const std::string gnuplot = find_gnuplot();
  const fs::path err = fs::temp_directory_path() / fmt::format("servoscope-gnuplot-{}.err", ::getpid());
  std::error_code ec;
  fs::remove(out_, ec);
  {
    // gnuplot-iostream owns the pipe to the child; closing it waits for gnuplot.
    // "|| true": gnuplot's own messages (in err) say what failed; its exit
    // status would only make gnuplot-iostream print a line of its own.
    Gnuplot gp(fmt::format("'{}' 2>'{}' || true", gnuplot, err.string()));
    gp << cmd_.str() << "unset output\nexit\n";
    gp.flush();
  }
  std::ifstream e(err);
  std::stringstream msg;
  msg << e.rdbuf();
  fs::remove(err, ec);
  // gnuplot reports errors as `"-" line N: …`; warnings say "warning".
  std::string failure;
  std::istringstream lines(msg.str());
  for (std::string l; std::getline(lines, l);)
    if (l.find(" line ") != std::string::npos && l.find("warning") == std::string::npos) failure += (failure.empty() ? "" : "; ") + l;
  if (!failure.empty() || !fs::exists(out_) || fs::file_size(out_) == 0) {
    fs::remove(out_, ec);
    throw PlotError(fmt::format("gnuplot did not draw {}{}{}", out_, failure.empty() ? "" : ": ", failure));
  }
}

// A series' plot clause (its data queued): a point with its min–max a bin
// while there are few points; an envelope of the min–max per column and a
// line through the means once reduced.
std::string series_plot(Script& s, const MinMaxSeries& m, const Timescale& ts, double scale, double offset, const char* colour,
                        const std::string& title) {
  if (m.count() == 0) return fmt::format("NaN with points lc rgb '{}' title {}", colour, q(title + ": none"));
  const bool reduced = std::any_of(m.bins().begin(), m.bins().end(), [](const auto& b) { return b.n > 1; });
  if (!reduced) {
    s.data(gapped_rows(m, ts, scale, offset));
    return fmt::format("'-' using 1:2:3:4 with yerrorbars lc rgb '{}' pt 7 ps 0.35 title {}", colour, q(title));
  }
  const auto rows = gapped_rows(m, ts, scale, offset);
  s.data(rows);
  s.data(rows);
  return fmt::format("'-' using 1:3:4 with filledcurves fc rgb '{0}' fs transparent solid 0.35 noborder title {1}, "
                     "'-' using 1:2 with lines lc rgb '{0}' title 'mean per column'",
                     colour, q(title + " (min–max per column)"));
}

// The capture's span on the time axis (seconds).
std::string time_range(const FileResult& r) {
  const double a = r.timescale.seconds(r.start), b = r.timescale.seconds(r.end);
  return b > a ? fmt::format("set xrange [{}:{}]\n", a, b) : fmt::format("set xrange [{}:{}]\n", a, a + 1);
}

// The y range of the width axis: the data and the spec's band with margins.
std::pair<double, double> width_range(const PlotRecorder& r, const Spec* spec) {
  double lo = 1e300, hi = -1e300;
  for (const auto& b : r.widths.bins())
    if (b.n) lo = std::min(lo, b.min * 1e3), hi = std::max(hi, b.max * 1e3);
  if (spec) {
    lo = std::min(lo, ms(spec->pulse_min - spec->tolerance));
    hi = std::max(hi, ms(spec->pulse_max + spec->tolerance));
  }
  if (!(hi > lo)) lo = 0, hi = 3;
  const double m = (hi - lo) * 0.12;
  return {std::max(0.0, lo - m), hi + m};
}

bool is_width_rule(Rule r) {
  return r == Rule::pulse_width || r == Rule::state_width || r == Rule::register_mismatch || r == Rule::para_state;
}

void timeline(const PlotContext& c, const std::string& out) {
  const FileResult& res = *c.result;
  const PlotRecorder& rec = *c.recorder;
  const Timescale& ts = res.timescale;
  const Spec* spec = c.spec;
  Script s(out, 1100, 540);
  auto& g = s.cmd();
  const auto [ylo, yhi] = width_range(rec, spec);
  g << "set title " << q(fmt::format("{} — {}: {} pulses, {}", fs::path(res.file).filename().string(), res.signal,
                                     res.pulses(), res.passed() ? "pass" : fmt::format("FAIL ({} violations)", res.violations.total())))
    << "\n";
  g << "set xlabel 'time (s)'\nset ylabel 'pulse width (ms)'\nset grid lc rgb '#dddddd'\n" << time_range(res);
  g << fmt::format("set yrange [{}:{}]\nset ytics nomirror\n", ylo, yhi);
  g << "set key below horizontal\n";
  int obj = 0;
  if (spec) {
    const double mn = ms(spec->pulse_min), mx = ms(spec->pulse_max), tol = ms(spec->tolerance);
    g << fmt::format("set object {} rect from graph 0, first {} to graph 1, first {} behind fc rgb '#e3f4e3' fs solid 1 noborder\n",
                     ++obj, mn, mx);
    g << fmt::format("set object {} rect from graph 0, first {} to graph 1, first {} behind fc rgb '#fff2c2' fs solid 1 noborder\n",
                     ++obj, mn - tol, mn);
    g << fmt::format("set object {} rect from graph 0, first {} to graph 1, first {} behind fc rgb '#fff2c2' fs solid 1 noborder\n",
                     ++obj, mx, mx + tol);
    g << fmt::format("set label {} at graph 0.005, first {} left offset 0,0.6 tc rgb '#2d7a2d' front\n",
                     q(fmt::format("spec {} … {} ± {}", duration_text(ms(spec->pulse_min) / 1e3),
                                   duration_text(ms(spec->pulse_max) / 1e3), duration_text(tol / 1e3))),
                     mx + tol);
    // the angle the width commands, on the right
    g << fmt::format("set y2range [{}:{}]\nset y2tics\nset y2label 'angle (°)'\n", spec->angle_of(ylo / 1e3),
                     spec->angle_of(yhi / 1e3));
  }
  // states: each segment's window as a coloured band, numbered
  if (spec && rec.states_known) {
    int labels = 0;
    for (const auto& seg : rec.segments) {
      const StateSpec* st = spec->state(seg.state);
      if (!st) continue;
      const double t0 = ts.seconds(seg.from), t1 = ts.seconds(seg.to);
      g << fmt::format("set object {} rect from {}, {} to {}, {} fc rgb '{}' fs transparent solid 0.35 noborder behind\n",
                       ++obj, t0, ms(st->lo()), t1, ms(st->hi()), kStateColour[static_cast<std::size_t>(seg.state)]);
      if (labels++ < 300)
        g << fmt::format("set label {} at {}, {} center offset 0,0.7 tc rgb '{}' front\n", q(std::to_string(seg.state)),
                         (t0 + t1) / 2, ms(st->hi()), kStateColour[static_cast<std::size_t>(seg.state)]);
    }
  }
  // end-angle dwells: spans over the whole height
  std::vector<const Violation*> kept;
  for (const auto& v : res.violations.kept()) kept.push_back(&v);
  for (const Violation* v : kept) {
    if (v->rule != Rule::end_dwell) continue;
    const double t0 = ts.seconds(v->at), t1 = ts.seconds(v->at + v->measured);
    g << fmt::format("set object {} rect from {}, graph 0 to {}, graph 1 fc rgb '{}' fs transparent solid 0.12 noborder behind\n",
                     ++obj, t0, t1, kViolationColour);
    g << fmt::format("set label {} at {}, graph 0.96 left offset 0.3,0 tc rgb '{}' front\n",
                     q(fmt::format("end-dwell {}", short_duration(ts.seconds(v->measured)))), t0, kViolationColour);
  }
  std::string plot = "plot " + series_plot(s, rec.widths, ts, 1e3, 0, kDataColour, "pulse width");
  // violations, a series per rule; those that are not widths sit near the top
  const double top = yhi - (yhi - ylo) * 0.04;
  const double span = std::max(ts.seconds(res.end - res.start), 1e-9);
  std::vector<std::tuple<double, double, std::string>> labels;
  const std::array<int, kRuleCount> pt{7, 9, 11, 5, 13, 3, 1, 2};
  for (std::size_t r = 0; r < kRuleCount; ++r) {
    const Rule rule = static_cast<Rule>(r);
    if (res.violations.count(rule) == 0 || rule == Rule::end_dwell) continue;
    std::vector<std::tuple<double, double>> pts;
    double last_label = -1e300;
    for (const Violation* v : kept) {
      if (v->rule != rule) continue;
      const double y = is_width_rule(rule) ? ts.seconds(v->measured) * 1e3 : top;
      pts.emplace_back(ts.seconds(v->at), std::clamp(y, ylo, yhi));
      // one label for a cluster: the next only a twentieth of the time axis on
      const double x = ts.seconds(v->at);
      if (labels.size() < 40 && (last_label < -1e299 || x - last_label > span / 20)) {
        labels.emplace_back(x, std::clamp(y, ylo, yhi), std::string(rule_name(rule)));
        last_label = x;
      }
    }
    plot += fmt::format(", '-' using 1:2 with points pt {} ps 1.3 lw 1.5 lc rgb '{}' title {}", pt[r] + 0, kViolationColour,
                        q(fmt::format("{}: {}", rule_name(rule), res.violations.count(rule))));
    s.data(pts);
  }
  if (res.violations.count(Rule::end_dwell))
    plot += fmt::format(", NaN with boxes fs transparent solid 0.12 lc rgb '{}' title {}", kViolationColour,
                        q(fmt::format("end-dwell: {}", res.violations.count(Rule::end_dwell))));
  if (!labels.empty()) {
    std::vector<std::tuple<double, double, std::string>> quoted;
    for (auto& [t, y, name] : labels) quoted.emplace_back(t, y, q(name));
    plot += fmt::format(", '-' using 1:2:3 with labels offset 0,1.1 font ',9' tc rgb '{}' notitle", kViolationColour);
    s.data(quoted);
  }
  s.plot(plot);
  s.run();
}

void histogram(const PlotContext& c, const std::string& out) {
  const FileResult& res = *c.result;
  const PlotRecorder& rec = *c.recorder;
  const WidthHistogram& h = rec.histogram;
  const Spec* spec = c.spec;
  Script s(out, 1000, 480);
  auto& g = s.cmd();
  std::uint64_t under = 0, over = 0;
  for (int st = 0; st <= 12; ++st) under += h.under[st], over += h.over[st];
  g << "set title " << q(fmt::format("{} — pulse widths{}{}", fs::path(res.file).filename().string(),
                                     rec.states_known ? " by state" : "",
                                     under + over ? fmt::format(" ({} below, {} above the range shown)", under, over) : ""))
    << "\n";
  g << "set xlabel 'pulse width (ms)'\nset ylabel 'pulses'\nset grid ytics lc rgb '#dddddd'\nset key top right\n";
  g << fmt::format("set xrange [{}:{}]\nset yrange [0:*]\nset style fill transparent solid 0.75 noborder\nset boxwidth {}\n",
                   ms(h.lo), ms(h.hi), ms(h.bin_width()));
  int obj = 0;
  if (spec) {
    for (Femtos x : {spec->pulse_min, spec->pulse_max})
      g << fmt::format("set arrow from {}, graph 0 to {}, graph 1 nohead dt 2 lc rgb '#2d7a2d'\n", ms(x), ms(x));
    g << fmt::format("set label {} at {}, graph 1 right offset -0.3,-0.8 tc rgb '#2d7a2d'\n",
                     q(fmt::format("max {}", duration_text(ms(spec->pulse_max) / 1e3))), ms(spec->pulse_max));
    g << fmt::format("set label {} at {}, graph 1 left offset 0.3,-0.8 tc rgb '#2d7a2d'\n",
                     q(fmt::format("min {}", duration_text(ms(spec->pulse_min) / 1e3))), ms(spec->pulse_min));
    if (rec.states_known)
      for (const auto& st : spec->states) {
        const char* col = kStateColour[static_cast<std::size_t>(st.id)];
        g << fmt::format("set object {} rect from {}, graph 0 to {}, graph 1 fc rgb '{}' fs transparent solid 0.18 noborder behind\n",
                         ++obj, ms(st.lo()), ms(st.hi()), col);
        g << fmt::format("set label {} at {}, graph 0.93 center tc rgb '{}' front\n", q(std::to_string(st.id)),
                         ms(st.width), col);
      }
  }
  std::string plot;
  for (int st = 0; st <= 12; ++st) {
    std::vector<std::tuple<double, std::uint32_t>> rows;
    std::uint64_t n = 0;
    for (std::size_t k = 0; k < WidthHistogram::kBins; ++k) {
      const std::uint32_t v = h.counts[static_cast<std::size_t>(st)][k];
      n += v;
      if (v) rows.emplace_back(ms(h.lo + static_cast<Femtos>(k) * h.bin_width() + h.bin_width() / 2), v);
    }
    if (rows.empty()) continue;
    const std::string title = !rec.states_known ? fmt::format("all pulses ({})", n)
                              : st == 0         ? fmt::format("no state ({})", n)
                                                : fmt::format("state {} {} ({})", st, para::state_symbol(st), n);
    plot += fmt::format("{}'-' using 1:2 with boxes lc rgb '{}' title {}", plot.empty() ? "plot " : ", ",
                        rec.states_known ? kStateColour[static_cast<std::size_t>(st)] : kDataColour, q(title));
    s.data(rows);
  }
  if (plot.empty()) {
    g << "set yrange [0:1]\n";
    plot = "plot NaN title 'no pulses in the range'";
  }
  s.plot(plot);
  s.run();
}

void period(const PlotContext& c, const std::string& out) {
  const FileResult& res = *c.result;
  const PlotRecorder& rec = *c.recorder;
  const Timescale& ts = res.timescale;
  const Spec* spec = c.spec;
  Script s(out, 1100, 620);
  auto& g = s.cmd();
  const double nominal = spec && spec->has_period ? seconds_from_femtos(spec->period_nominal) : ts.seconds_f(res.period.mean());
  g << "set multiplot layout 2,1 title " << q(fmt::format("{} — frame period and jitter", fs::path(res.file).filename().string()))
    << "\n";
  g << "set grid lc rgb '#dddddd'\nset key below horizontal\nset ylabel 'period (ms)'\nset format x ''\n" << time_range(res);
  if (res.period.count() == 0) g << "set yrange [0:1]\n";
  g << "set lmargin 10\nset rmargin 4\n";
  if (spec && spec->has_period) {
    for (Femtos x : {spec->period_min, spec->period_max})
      g << fmt::format("set arrow from graph 0, first {} to graph 1, first {} nohead dt 2 lc rgb '{}'\n", ms(x), ms(x),
                       kViolationColour);
  }
  s.plot("plot " + series_plot(s, rec.periods, ts, 1e3, 0, kDataColour,
                                spec && spec->has_period
                                    ? fmt::format("period (limits {} … {})", duration_text(ms(spec->period_min) / 1e3),
                                                  duration_text(ms(spec->period_max) / 1e3))
                                    : std::string("period")));
  g << "unset arrow\nset format x '%g'\nset xlabel 'time (s)'\nset ylabel 'jitter (µs)'\n";
  // Jitter on the scale of the period limits, so one lost frame does not flatten it; beyond them is clipped.
  if (spec && spec->has_period) {
    const double lo = (seconds_from_femtos(spec->period_min) - nominal) * 1e6, hi = (seconds_from_femtos(spec->period_max) - nominal) * 1e6;
    const double m = (hi - lo) * 0.1;
    g << fmt::format("set yrange [{}:{}]\n", lo - m, hi + m);
    for (double y : {lo, hi}) g << fmt::format("set arrow from graph 0, first {0} to graph 1, first {0} nohead dt 2 lc rgb '{1}'\n", y, kViolationColour);
  }
  s.plot("plot " + series_plot(s, rec.periods, ts, 1e6, nominal, "#7a3d9a",
                                fmt::format("period − {} (σ {})", duration_text(nominal), duration_text(ts.seconds_f(res.period.stddev())))));
  g << "unset multiplot\n";
  s.run();
}

void lattice(const PlotContext& c, const std::string& out) {
  const pa_control fallback = PA_CONTROL_DEFAULT;
  const pa_control ctl = c.control ? *c.control : c.spec ? c.spec->control : fallback;
  const para::Chain chain = c.chain ? *c.chain : c.spec ? c.spec->chain : para::Chain::canonical;
  Script s(out, 760, 760);
  auto& g = s.cmd();
  g << "set title " << q(fmt::format("Para-analyzer lattice: C1 = {}, C2 = {}, C3 = {}, C4 = {}{}", para::format_permille(ctl.c1),
                                     para::format_permille(ctl.c2), para::format_permille(ctl.c3),
                                     para::format_permille(ctl.c4), chain == para::Chain::seed ? " (seed chain)" : ""))
    << "\n";
  g << "set size ratio 1\nset xrange [0:1]\nset yrange [0:1]\nset xlabel 'μ — favourable evidence'\n"
       "set ylabel 'λ — unfavourable evidence'\nunset colorbox\nset cbrange [-0.5:12.5]\nset palette maxcolors 13\n"
       "set palette defined (";
  for (int i = 0; i <= 12; ++i) g << (i ? ", " : "") << i << " '" << (i == 0 ? "#ffffff" : kStateColour[static_cast<std::size_t>(i)]) << "'";
  g << ")\nset key below\nset grid front lc rgb '#ffffff' lw 0.5\n";
  // the regions, on a 2-per-mille raster; each state's label at its centroid
  constexpr int kStep = 4;
  std::vector<std::tuple<double, double, int>> img;
  std::array<double, 13> sx{}, sy{}, sn{};
  for (int l = 0; l <= 1000; l += kStep)
    for (int m = 0; m <= 1000; m += kStep) {
      const int st = para::state_of(m, l, ctl, chain);
      img.emplace_back(m / 1000.0, l / 1000.0, st);
      sx[st] += m, sy[st] += l, ++sn[st];
    }
  s.data(img);
  std::string plot = "plot '-' using 1:2:3 with image notitle";
  std::vector<std::tuple<double, double, std::string>> labels;
  for (int st = 1; st <= 12; ++st)
    if (sn[st] > 0)
      labels.emplace_back(sx[st] / sn[st] / 1000.0, sy[st] / sn[st] / 1000.0,
                          q(fmt::format("{} {}", st, para::state_symbol(st))));
  s.data(labels);
  plot += ", '-' using 1:2:3 with labels font ',11' tc rgb '#000000' notitle";
  if (!c.trajectory.empty()) {
    std::vector<std::tuple<double, double>> pts;
    for (auto [m, l] : c.trajectory) pts.emplace_back(m / 1000.0, l / 1000.0);
    s.data(pts);
    plot += fmt::format(", '-' using 1:2 with linespoints lw 1.2 pt 7 ps 0.4 lc rgb '#000000' title {}",
                        q(fmt::format("(μ, λ) of {} ({} points)", fs::path(c.trajectory_source).filename().string(), pts.size())));
  }
  s.plot(plot);
  s.run();
}

void zoom(const PlotContext& c, const std::string& out) {
  const FileResult& res = *c.result;
  const PulseZoom& z = *c.zoom;
  const Timescale& ts = res.timescale;
  Script s(out, 1000, 520);
  auto& g = s.cmd();
  // times in ms from the rising crossing
  Tick rise = z.from, fall = z.to;
  for (auto [t, level] : z.crossings) {
    if (level == 1 && rise == z.from) rise = t;
    if (level == 0 && t > rise && fall == z.to) fall = t;
  }
  const double t0 = ts.seconds(rise);
  auto rel = [&](Tick t) { return (ts.seconds(t) - t0) * 1e3; };
  const double res_s = seconds_from_femtos(res.resolution);
  g << "set title " << q(fmt::format("{} — one pulse: width {} between the interpolated crossings (sample interval {})",
                                     fs::path(res.file).filename().string(), format_duration(ts.seconds(fall - rise), res_s),
                                     duration_text(res_s)))
    << "\n";
  g << "set xlabel 'time from the rising crossing (ms)'\nset ylabel 'volts'\nset grid lc rgb '#dddddd'\nset key below horizontal\n";
  g << fmt::format("set xrange [{}:{}]\n", rel(z.from), rel(z.to));
  const double amp = z.high - z.low;
  g << fmt::format("set yrange [{}:{}]\n", z.low - 0.25 * amp, z.high + 0.25 * amp);
  g << fmt::format("set object 1 rect from graph 0, first {} to graph 1, first {} behind fc rgb '#ffe3a3' fs solid 0.6 noborder\n",
                   z.lower, z.upper);
  auto hline = [&](double y, const char* colour, const char* dash, const std::string& label) {
    g << fmt::format("set arrow from graph 0, first {0} to graph 1, first {0} nohead lc rgb '{1}' dt {2} front\n", y, colour, dash);
    g << fmt::format("set label {} at graph 0.995, first {} right offset 0,0.6 tc rgb '{}' front\n", q(label), y, colour);
  };
  hline(z.high, "#2d7a2d", "1", fmt::format("high {:.4g} V", z.high));
  hline(z.low, "#2d7a2d", "1", fmt::format("low {:.4g} V", z.low));
  hline(z.mid, "#b36b00", "2", fmt::format("50 % reference {:.4g} V, hysteresis {:.4g}…{:.4g} V", z.mid, z.lower, z.upper));
  for (auto [t, level] : z.crossings) {
    g << fmt::format("set arrow from {0}, graph 0 to {0}, graph 1 nohead lc rgb '{1}' front\n", rel(t), kViolationColour);
    g << fmt::format("set label {} at {}, graph 0.06 {} offset {},0 tc rgb '{}' front\n",
                     q(fmt::format("{} {}", level ? "rise" : "fall", format_instant(ts.seconds(t), res_s))), rel(t),
                     level ? "left" : "right", level ? "0.4" : "-0.4", kViolationColour);
  }
  std::vector<std::tuple<double, double, double, double>> rows;
  const auto& bins = z.samples.bins();
  bool reduced = false;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const auto& b = bins[k];
    if (b.n == 0) continue;
    reduced = reduced || b.n > 1;
    const double t = b.n == 1 ? rel(b.first)
                              : rel(z.samples.origin()) + (static_cast<double>(k) + 0.5) * ts.seconds_f(static_cast<double>(z.samples.bin_width())) * 1e3;
    rows.emplace_back(t, b.mean(), b.min, b.max);
  }
  s.data(rows);
  s.plot(fmt::format("plot '-' using 1:2{} lc rgb '{}' pt 7 ps 0.45 title {}", reduced ? ":3:4 with yerrorlines" : " with linespoints",
                     kDataColour, q(reduced ? "samples (min–max per column)" : "samples")));
  s.run();
}

}  // namespace

std::string_view plot_kind_name(PlotKind k) {
  switch (k) {
    case PlotKind::timeline: return "timeline";
    case PlotKind::histogram: return "histogram";
    case PlotKind::period: return "period";
    case PlotKind::lattice: return "lattice";
    case PlotKind::zoom: return "zoom";
  }
  return "?";
}

std::optional<PlotKind> parse_plot_kind(std::string_view name) {
  for (PlotKind k : kPlotKinds)
    if (plot_kind_name(k) == name) return k;
  return std::nullopt;
}

std::string find_gnuplot() {
  if (const char* env = std::getenv("SERVOSCOPE_GNUPLOT"); env && *env) {
    if (executable(env)) return env;
    throw PlotError(fmt::format("SERVOSCOPE_GNUPLOT={} is not an executable; unset it or install the Debian package gnuplot-nox", env));
  }
  if (const char* path = std::getenv("PATH")) {
    std::string_view p = path;
    while (!p.empty()) {
      const auto colon = p.find(':');
      const std::string dir(p.substr(0, colon));
      const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/gnuplot";
      if (executable(candidate)) return candidate;
      if (colon == std::string_view::npos) break;
      p.remove_prefix(colon + 1);
    }
  }
  throw PlotError("gnuplot is not installed: plots need it (Debian package gnuplot-nox: apt-get install gnuplot-nox)");
}

void render_plot(PlotKind kind, const PlotContext& c, const std::string& out) {
  const bool needs_capture = kind != PlotKind::lattice;
  if (needs_capture && (!c.result || (!c.recorder && kind != PlotKind::zoom)))
    throw PlotError(fmt::format("the {} plot needs a capture", plot_kind_name(kind)));
  switch (kind) {
    case PlotKind::timeline: return timeline(c, out);
    case PlotKind::histogram: return histogram(c, out);
    case PlotKind::period: return period(c, out);
    case PlotKind::lattice: return lattice(c, out);
    case PlotKind::zoom:
      if (!c.zoom) throw PlotError("the zoom plot needs a pulse of a scope capture");
      return zoom(c, out);
  }
}

}  // namespace servoscope

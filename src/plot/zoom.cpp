#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gnuplot_script.hpp"
#include "servoscope/para/para.hpp"

namespace servoscope::plotting {

namespace fs = std::filesystem;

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
                     q(fmt::format("{} {}", level ? "rise" : "fall", format_instant(t, ts, res_s))), rel(t),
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

}  // namespace servoscope::plotting

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gnuplot_script.hpp"
#include "servoscope/para/para.hpp"

namespace servoscope::plotting {

namespace fs = std::filesystem;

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

}  // namespace servoscope::plotting

// `servoscope diff --plot`: the two runs' width timelines on one time axis.
#include <algorithm>
#include <filesystem>

#include "gnuplot_script.hpp"
#include "servoscope/plot/file_plots.hpp"

namespace servoscope {

void draw_width_overlay(const FileResult& base, const PlotRecorder& base_rec, const FileResult& now,
                        const PlotRecorder& now_rec, const Spec* spec, const std::string& out) {
  using namespace plotting;
  namespace fs = std::filesystem;
  Script s(out, 1100, 540);
  auto& g = s.cmd();
  const auto [blo, bhi] = width_range(base_rec, spec);
  const auto [nlo, nhi] = width_range(now_rec, spec);
  g << "set title " << q(fmt::format("{} against {} — {}", fs::path(now.file).filename().string(),
                                     fs::path(base.file).filename().string(), now.signal))
    << "\n";
  g << "set xlabel 'time (s)'\nset ylabel 'pulse width (ms)'\nset grid lc rgb '#dddddd'\nset key below horizontal\n";
  const double t0 = std::min(base.timescale.seconds(base.start), now.timescale.seconds(now.start));
  const double t1 = std::max(base.timescale.seconds(base.end), now.timescale.seconds(now.end));
  g << fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", t0, t1 > t0 ? t1 : t0 + 1, std::min(blo, nlo), std::max(bhi, nhi));
  if (spec)
    g << fmt::format("set object 1 rect from graph 0, first {} to graph 1, first {} behind fc rgb '#e3f4e3' fs solid 1 noborder\n",
                     ms(spec->pulse_min), ms(spec->pulse_max));
  // the base first and grey, so that the new run is drawn over it
  const std::string plot = "plot " + series_plot(s, base_rec.widths, base.timescale, 1e3, 0, "#9a9a9a", "base: " + base.file) +
                           ", " + series_plot(s, now_rec.widths, now.timescale, 1e3, 0, kDataColour, "new: " + now.file);
  s.plot(plot);
  s.run();
}

}  // namespace servoscope

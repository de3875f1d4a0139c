#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gnuplot_script.hpp"
#include "servoscope/para/para.hpp"

namespace servoscope::plotting {

namespace fs = std::filesystem;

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

}  // namespace servoscope::plotting

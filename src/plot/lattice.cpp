#include <algorithm>
#include <cmath>
#include <filesystem>

#include "gnuplot_script.hpp"
#include "servoscope/para/para.hpp"

namespace servoscope::plotting {

namespace fs = std::filesystem;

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
                          qdata(fmt::format("{} {}", st, para::state_symbol(st))));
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

}  // namespace servoscope::plotting

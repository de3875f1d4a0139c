// The path plot: the world's walls, the robot's track coloured by the
// Para-analyzer state in force, the footprint drawn where it touched a
// wall, the goal line. Equal scales on both axes: a corridor as it is. The
// title says what the track is: a capture's pose, which a scripts/corridor
// run predicts with the bicycle model and does not measure.
#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "gnuplot_script.hpp"
#include "servoscope/para/para.hpp"

namespace servoscope::plotting {

namespace fs = std::filesystem;

void path(const PlotContext& c, const std::string& out) {
  const FileResult& res = *c.result;
  const DisplacementFigures& d = *res.displacement;
  Script s(out, 1100, 560);
  auto& g = s.cmd();
  g << "set title " << q(fmt::format("{} — the robot's track in {}\n(the capture's pose: a scripts/corridor run's is the "
                                     "bicycle model's prediction, not a measurement)",
                                     fs::path(res.file).filename().string(), d.world))
    << "\n";
  g << "set grid lc rgb '#eeeeee'\nset key below horizontal maxrows 3\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n";
  g << "set size ratio -1\n";
  // the view: the walls and the track, with a margin
  double x0 = d.start.x, x1 = d.start.x, y0 = d.start.y, y1 = d.start.y;
  auto grow = [&](Vec2 p) { x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y); };
  for (const Wall& w : d.walls) grow(w.from), grow(w.to);
  for (const TrackPoint& p : d.points) grow(p.at);
  const double m = 0.05 * std::max(x1 - x0, y1 - y0) + d.radius_m;
  g << fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", x0 - m, x1 + m, y0 - m, y1 + m);
  g << fmt::format("set arrow from {0}, graph 0 to {0}, graph 1 nohead dt 2 lw 1.5 lc rgb '#2ca02c'\n", d.goal_x_m);
  // walls, one segment each
  std::vector<std::array<double, 2>> walls;
  for (const Wall& w : d.walls) {
    walls.push_back({w.from.x, w.from.y});
    walls.push_back({w.to.x, w.to.y});
    walls.push_back({NAN, NAN});
  }
  s.data(walls);
  std::string clauses = "'-' using 1:2 with lines lw 4 lc rgb '#333333' title 'walls'";
  clauses += fmt::format(", NaN with lines dt 2 lw 1.5 lc rgb '#2ca02c' title {}", q(fmt::format("goal x = {:g} m", d.goal_x_m)));
  // the track: one series a state, broken where another state holds
  std::array<bool, 13> seen{};
  for (const TrackPoint& p : d.points) seen[static_cast<std::size_t>(std::clamp(p.state, 0, 12))] = true;
  const bool states = !d.state_signal.empty();
  for (int st = 0; st <= 12; ++st) {
    if (states ? !seen[static_cast<std::size_t>(st)] : st > 0) continue;
    std::vector<std::array<double, 2>> rows;
    for (std::size_t i = 0; i < d.points.size(); ++i) {
      const TrackPoint& p = d.points[i];
      const bool mine = !states || p.state == st;
      // a run of this state's points, joined to the next point so that
      // the track has no holes where the state changes
      if (mine) {
        rows.push_back({p.at.x, p.at.y});
        if (i + 1 < d.points.size() && states && d.points[i + 1].state != st)
          rows.push_back({d.points[i + 1].at.x, d.points[i + 1].at.y}), rows.push_back({NAN, NAN});
      }
    }
    s.data(rows);
    const std::string title = states ? fmt::format("state {} {}", st, para::state_symbol(st)) : std::string("track");
    clauses += fmt::format(", '-' using 1:2 with lines lw 2 lc rgb '{}' title {}",
                           states ? kStateColour[static_cast<std::size_t>(st)] : kDataColour, q(title));
  }
  // where the footprint touched a wall: the footprint itself
  std::vector<std::array<double, 2>> hits;
  for (const Violation& v : res.violations.kept()) {
    if (v.rule != Rule::collision) continue;
    for (int k = 0; k <= 48; ++k) {
      const double a = 2 * std::numbers::pi * k / 48;
      hits.push_back({v.x_m + d.radius_m * std::cos(a), v.y_m + d.radius_m * std::sin(a)});
    }
    hits.push_back({NAN, NAN});
  }
  if (!hits.empty()) {
    s.data(hits);
    // filled, so that no state's line colour can be taken for it
    clauses += fmt::format(", '-' using 1:2 with filledcurves closed fc rgb '{}' fs transparent solid 0.45 border lc rgb '{}' title {}",
                           kViolationColour, kViolationColour, q(fmt::format("collision: the footprint ({:g} m) touching", d.radius_m)));
  }
  std::vector<std::array<double, 2>> start{{d.start.x, d.start.y}};
  s.data(start);
  clauses += ", '-' using 1:2 with points pt 7 ps 1.5 lc rgb '#000000' title 'start'";
  s.plot("plot " + clauses);
  s.run();
}

}  // namespace servoscope::plotting

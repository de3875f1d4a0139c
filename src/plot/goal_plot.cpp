#include "servoscope/plot/goal_plot.hpp"

#include <algorithm>
#include <filesystem>

#include "gnuplot_script.hpp"

namespace servoscope {

void GoalRecorder::on_state(Tick t, int state) {
  if (!segments.empty()) segments.back().to = t;
  if (state < 0) return;
  if (segments.size() >= PlotRecorder::kMaxSegments) {
    segments_truncated = true;
    return;
  }
  segments.push_back({t, t, state, 0});
}

void GoalRecorder::on_goal(const dxl::GoalWrite& g, int) {
  goals.add(g.at, g.position);  // units: the spec's map makes them degrees when drawn
  if (first < 0) first = g.at;
  last = g.at;
  if (!segments.empty()) ++segments.back().pulses;
}

void render_goal_timeline(const SerialResult& r, const GoalRecorder& rec, const Spec& spec, const std::string& out) {
  using namespace plotting;
  const auto& c = r.capture;
  const Timescale& ts = c.timescale;
  const auto& d = *spec.dynamixel;
  const dxl::PositionMap& map = d.positions;
  Script s(out, 1100, 540);
  auto& g = s.cmd();
  const std::string verdict = r.verdict() == "pass" ? "pass" : r.verdict() == "uncertain" ? "UNCERTAIN"
                                                                 : fmt::format("FAIL ({} violation{})", r.total(), r.total() == 1 ? "" : "s");
  g << "set title " << q(fmt::format("{} — Dynamixel ID {} on {}: {} goal writes, {}",
                                     std::filesystem::path(c.file).filename().string(), d.id, c.signal, r.goals, verdict))
    << "\n";
  const double t0 = ts.seconds(c.start), t1 = std::max(ts.seconds(c.end), t0 + 1e-6);
  g << fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", t0, t1, -map.max_deg / 60, map.max_deg * 61 / 60);
  g << "set xlabel 'time (s)'\nset ylabel " << q(fmt::format("goal position (degrees, 0..{} = 0..{:g}°)", map.max, map.max_deg))
    << "\nset grid lc rgb '#dddddd'\n";
  g << "set key below horizontal\n";
  const double cw = map.degrees(d.cw_limit), ccw = map.degrees(d.ccw_limit);
  int obj = 0;
  g << fmt::format("set object {} rect from graph 0, first {} to graph 1, first {} behind fc rgb '#e3f4e3' fs solid 1 noborder\n",
                   ++obj, cw, ccw);
  if (spec.has_end_dwell)
    for (auto [a, b] : {std::pair{cw, cw + spec.zone_deg}, std::pair{ccw - spec.zone_deg, ccw}})
      g << fmt::format("set object {} rect from graph 0, first {} to graph 1, first {} behind fc rgb '#fff2c2' fs solid 1 noborder\n",
                       ++obj, a, b);
  g << fmt::format("set label {} at graph 0.005, first {} left offset 0,0.6 tc rgb '#2d7a2d' front\n",
                   q(fmt::format("angle limits {}..{} ({:.1f}..{:.1f}°)", d.cw_limit, d.ccw_limit, cw, ccw)), ccw);
  // each state's commanded angle while it was in force
  std::vector<std::vector<double>> bands;
  int label = 0;
  for (const auto& seg : rec.segments) {
    const StateSpec* st = spec.state(seg.state);
    if (!st) continue;
    const Tick to = seg.to > seg.from ? seg.to : c.end;
    const double y = map.degrees(st->position);
    g << fmt::format("set arrow from first {0}, first {1} to first {2}, first {1} nohead lw 6 lc rgb '{3}' back\n",
                     ts.seconds(seg.from), y, ts.seconds(to), kStateColour[static_cast<std::size_t>(seg.state)]);
    if (++label <= 200)
      g << fmt::format("set label {} at first {}, first {} left offset 0,0.8 tc rgb '{}' font ',8'\n", q(std::to_string(seg.state)),
                       ts.seconds(seg.from), y, kStateColour[static_cast<std::size_t>(seg.state)]);
  }
  std::string plot = "plot " + series_plot(s, rec.goals, ts, map.max_deg / map.max, 0, kDataColour, "goal written");
  std::vector<std::vector<double>> marks;
  for (const auto& v : r.kept)
    if (v.rule == SerialRule::state_position || v.rule == SerialRule::goal_limit)
      marks.push_back({ts.seconds(v.at), map.degrees(static_cast<int>(v.measured))});
  if (!marks.empty()) {
    s.data(marks);
    plot += fmt::format(", '-' using 1:2 with points pt 2 ps 1.4 lc rgb '{}' title 'state-position / goal-limit'", kViolationColour);
  }
  std::vector<std::vector<double>> others;
  for (const auto& v : r.kept)
    if (v.rule != SerialRule::state_position && v.rule != SerialRule::goal_limit && v.rule != SerialRule::signal)
      others.push_back({ts.seconds(v.at), -2.0});
  if (!others.empty()) {
    s.data(others);
    plot += fmt::format(", '-' using 1:2 with points pt 9 ps 1.2 lc rgb '{}' title 'other violations (see the report)'",
                        kViolationColour);
  }
  if (!rec.segments.empty()) plot += ", NaN with lines lw 6 lc rgb '#888888' title \"each state's commanded angle\"";
  s.plot(plot);
  s.run();
}

}  // namespace servoscope

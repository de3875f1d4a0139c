#include "displacement_stage.hpp"

#include <bit>
#include <cmath>

#include <fmt/format.h>

#include "servoscope/read/formats.hpp"
#include "servoscope/read/signal_select.hpp"
#include "state_bits.hpp"
#include "servoscope/world/geometry.hpp"

namespace servoscope {
namespace {

// Follows the pose's two variables and judges each step of the track as it
// comes: constant memory, whatever the run's length.
class Track final : public CaptureSink {
 public:
  Track(FileResult& r, const World& w, ViolationLog& log, const std::string& state_signal)
      : r_(r), w_(w), log_(log), state_signal_(state_signal) {}

  std::vector<Probe> on_header(const CaptureHeader& h) override {
    // robot.x_m and robot.y_m (scripts/corridor's names); x_m and y_m in
    // any scope when no scope is named robot
    const VarInfo *x = nullptr, *y = nullptr;
    auto better = [](const VarInfo* had, const VarInfo& v) {
      return !had || (v.path.find("robot.") != std::string::npos && had->path.find("robot.") == std::string::npos);
    };
    for (const VarInfo& v : h.vars) {
      if (!v.is_real) continue;
      if (v.name == "x_m" && better(x, v)) x = &v;
      if (v.name == "y_m" && better(y, v)) y = &v;
    }
    if (!x || !y)
      throw InputError({r_.file, 0, 0},
                       fmt::format("--world needs the robot's track: real variables x_m and y_m (in a scope robot, as "
                                   "scripts/corridor writes them); this {} has {}",
                                   h.format, !x && !y ? "neither" : !x ? "no x_m" : "no y_m"));
    f_.x_signal = x->path;
    f_.y_signal = y->path;
    std::vector<Probe> probes{Probe{x->signal, -1}, Probe{y->signal, -1}};
    // the state, to colour the path by (the first pass has judged it)
    if (!state_signal_.empty()) {
      const auto parts = StateBits::parts(state_signal_);
      for (auto part : parts)
        probes.push_back(parts.size() == 1 ? select_value(h, r_.file, part).probe : select_signal(h, r_.file, part).probe);
      bits_ = StateBits(parts.size());
      f_.state_signal = state_signal_;
    }
    return probes;
  }

  void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) override {
    if (probe >= 2) {  // a part of the state signal: it colours the poses from here on
      if (have_value_ && t != now_) flush();
      const std::uint64_t st = bits_.set(probe - 2, v);
      state_ = st > 12 ? 0 : static_cast<int>(st);
      return;
    }
    if (have_value_ && t != now_) flush();
    now_ = t;
    line_ = line;
    have_value_ = true;
    const double d = std::bit_cast<double>(v.bits);
    if (!std::isfinite(d)) throw InputError({r_.file, line, 0}, fmt::format("the robot's {} is not a number", probe ? "y_m" : "x_m"));
    (probe ? y_ : x_) = d;
    (probe ? have_y_ : have_x_) = true;
  }
  void on_start(Tick) override {}
  void on_end(Tick, Tick end) override {
    if (have_value_) flush();
    end_ = end;
  }
  // The capture's last instant: the last pose holds until then (a VCD
  // writes a pose only when it changes; a robot standing still writes none).
  Tick end() const { return end_; }

  DisplacementFigures figures() const { return f_; }
  bool any() const { return f_.poses > 0; }

 private:
  // The pose of the instant now_, once its values are all in: each pose
  // once, however many other values (the state) come between.
  void flush() {
    have_value_ = false;
    if (!have_x_ || !have_y_) return;  // the pose is whole once both are known
    pose(now_, {x_, y_}, line_);
  }

  void pose(Tick t, Vec2 p, std::uint32_t line) {
    const double radius = w_.robot.radius_m;
    if (f_.poses++ == 0) {
      f_.first = t;
      f_.start = p;
      const Nearest n = nearest_wall(p, w_.walls);
      step(t, 0, n.distance - radius, p, n.wall, line);
      if (p.x >= w_.goal.x_m) f_.goal_at = t;
    } else {
      SweptNearest s = nearest_wall_swept(prev_, p, w_.walls);
      auto along = [&](double k) { return Vec2{prev_.x + (p.x - prev_.x) * k, prev_.y + (p.y - prev_.y) * k}; };
      if (s.distance <= radius && !touching_) {
        // the footprint meets the wall within the step: where it first
        // does (a point moving on a line is nearer a segment, then
        // farther: the distance is convex along the step, so bisect)
        double lo = 0, hi = s.along;
        for (int i = 0; i < 60; ++i) {
          const double mid = (lo + hi) / 2;
          (nearest_wall(along(mid), w_.walls).distance <= radius ? hi : lo) = mid;
        }
        const Nearest n = nearest_wall(along(hi), w_.walls);
        s = {n.distance, hi, n.point, n.wall};
      }
      const Tick at = prev_t_ + static_cast<Tick>(std::llround(s.along * static_cast<double>(t - prev_t_)));
      const Vec2 where = along(s.along);
      step(at, t - prev_t_, s.distance - radius, where, s.wall, line);
      f_.travelled_m += std::hypot(p.x - prev_.x, p.y - prev_.y);
      if (!f_.goal_at && prev_.x < w_.goal.x_m && p.x >= w_.goal.x_m) {
        const double k = (w_.goal.x_m - prev_.x) / (p.x - prev_.x);
        f_.goal_at = prev_t_ + static_cast<Tick>(std::ceil(k * static_cast<double>(t - prev_t_)));
      }
    }
    prev_ = p;
    prev_t_ = t;
    f_.last = t;
    f_.end = p;
    keep(t, p);
  }

  // The plot's reduced track: every stride-th pose, the stride doubled
  // (every other point dropped) whenever the points fill up; the newest
  // pose held apart, so that the track's end is always drawn.
  void keep(Tick t, Vec2 p) {
    const TrackPoint point{t, p, state_signal_.empty() ? -1 : state_};
    if ((f_.poses - 1) % f_.stride == 0) {
      if (f_.points.size() == kMaxTrackPoints) {
        std::size_t k = 0;
        for (std::size_t i = 0; i < f_.points.size(); i += 2) f_.points[k++] = f_.points[i];
        f_.points.resize(k);
        f_.stride *= 2;
      }
      if ((f_.poses - 1) % f_.stride == 0) {
        f_.points.push_back(point);
        last_kept_ = true;
        return;
      }
    }
    last_ = point;
    last_kept_ = false;
  }

 public:
  // The last pose, when the stride passed it by.
  void close() {
    if (!last_kept_ && f_.poses) f_.points.push_back(last_);
    last_kept_ = true;
  }

 private:

  // One step of the track, nearest a wall at `at` (`where`), `clearance`
  // from the footprint's edge.
  void step(Tick at, Tick length, double clearance, Vec2 where, std::size_t wall, std::uint32_t line) {
    if (clearance < f_.least_clearance_m) {
      f_.least_clearance_m = clearance;
      f_.least_at = at;
      f_.least_where = where;
      f_.least_wall_line = w_.walls.empty() ? 0 : w_.walls[wall].line;
    }
    const bool touching = clearance <= 0;
    if (touching) {
      f_.touching += length;
      if (!touching_) {
        ++f_.contacts;
        Violation v;
        v.rule = Rule::collision;
        v.at = at;
        v.line = line;
        v.x_m = where.x, v.y_m = where.y;
        v.metres = clearance;
        v.world_line = w_.walls[wall].line;
        v.relation = '<';
        log_.add(v);
      }
    }
    touching_ = touching;
  }

  FileResult& r_;
  const World& w_;
  ViolationLog& log_;
  std::string state_signal_;
  StateBits bits_;
  int state_ = 0;
  TrackPoint last_;
  bool last_kept_ = true;
  DisplacementFigures f_;
  Tick now_ = 0, prev_t_ = 0, end_ = 0;
  std::uint32_t line_ = 0;
  bool have_value_ = false, have_x_ = false, have_y_ = false, touching_ = false;
  double x_ = 0, y_ = 0;
  Vec2 prev_;
};

constexpr auto idx = [](Rule r) { return static_cast<std::size_t>(r); };

}  // namespace

void judge_displacement(FileResult& r, const std::string& file, const AnalysisOptions& options) {
  const World& w = *options.world;
  if (options.source || options.live || file == "-")
    throw InputError({r.file, 0, 0}, "--world reads the capture a second time, for the track: give it a file, not a stream");
  Track track(r, w, r.violations, options.state_signal);
  Warnings ignored;  // the first pass has said what the file's oddities are
  read_capture(file, options.format, track, ignored);
  track.close();
  DisplacementFigures f = track.figures();
  f.walls = w.walls;
  f.world = w.name;
  f.world_file = w.path;
  f.goal_x_m = w.goal.x_m;
  f.timeout = w.goal.timeout;
  f.radius_m = w.robot.radius_m;
  if (options.spec) f.min_clearance_m = options.spec->min_clearance_m;
  if (!track.any()) {
    r.checked[idx(Rule::collision)] = r.checked[idx(Rule::progress)] = false;
    r.not_judged[idx(Rule::collision)] = r.not_judged[idx(Rule::progress)] = "the track holds no pose";
    r.doubts.push_back({"track", "the capture declares the robot's x_m and y_m but gives them no value", 0});
    r.displacement = f;
    return;
  }
  const Timescale ts = r.timescale;
  r.checked[idx(Rule::collision)] = true;

  if (f.min_clearance_m) {
    r.checked[idx(Rule::clearance)] = true;
    if (f.least_clearance_m < *f.min_clearance_m) {
      Violation v;
      v.rule = Rule::clearance;
      v.at = f.least_at;
      v.x_m = f.least_where.x, v.y_m = f.least_where.y;
      v.metres = f.least_clearance_m;
      v.metres_limit = *f.min_clearance_m;
      v.world_line = f.least_wall_line;
      v.relation = '<';
      r.violations.add(v);
    }
  }

  const Tick timeout = ts.floor_ticks(f.timeout);
  f.last = std::max(f.last, track.end());
  if (f.goal_at && *f.goal_at - f.first <= timeout) {
    r.checked[idx(Rule::progress)] = true;
  } else if (f.goal_at || f.last - f.first >= timeout) {
    r.checked[idx(Rule::progress)] = true;
    Violation v;
    v.rule = Rule::progress;
    v.at = f.first + timeout;
    v.measured = f.goal_at ? *f.goal_at - f.first : f.last - f.first;
    v.limit = f.timeout;
    v.relation = f.goal_at ? '>' : '!';  // late, or never
    v.x_m = f.end.x, v.y_m = f.end.y;
    v.metres = f.goal_x_m;
    v.world_line = w.goal.line;
    r.violations.add(v);
  } else {
    // the track ends short of the goal before the timeout: the loop stopped
    // (a collision, --duration) or the capture was cut; nobody can tell
    r.not_judged[idx(Rule::progress)] =
        fmt::format("the track ends {:.3f} s after its start at x = {:.3f} m, short of goal.x_m = {:g} m and before the "
                    "timeout of {:g} s: whether the robot would have got there cannot be told",
                    ts.seconds(f.last - f.first), f.end.x, f.goal_x_m, seconds_from_femtos(f.timeout));
    r.doubts.push_back({"track", "it stops short of the goal before the timeout: progress cannot be judged", 0});
  }
  r.displacement = f;
}

}  // namespace servoscope

#include "servoscope/check/world_file.hpp"

#include <cmath>
#include <filesystem>

#include "toml_guard.hpp"
#include "toml_reader.hpp"

namespace servoscope {
namespace {

constexpr double kFar = 1e4;  // metres: a corridor, not a continent

Vec2 point(const TomlReader& r, const toml::table& t, std::string_view section, std::string_view key, bool required,
           Vec2 fallback = {}) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) r.fail(&t, fmt::format("[{}] needs '{}' = [x, y] in metres", section, key));
    return fallback;
  }
  const toml::array* a = n->as_array();
  if (!a || a->size() != 2) r.fail(n, fmt::format("{}.{} must be [x, y] in metres", section, key));
  double xy[2];
  for (std::size_t i = 0; i < 2; ++i) {
    const toml::node& e = (*a)[i];
    if (auto v = e.as_integer()) xy[i] = static_cast<double>(v->get());
    else if (auto f = e.as_floating_point()) xy[i] = f->get();
    else r.fail(&e, fmt::format("{}.{} must be [x, y] in metres (numbers)", section, key));
    if (!std::isfinite(xy[i]) || std::fabs(xy[i]) > kFar)
      r.fail(&e, fmt::format("{}.{}: {} is not a coordinate within ±10 km", section, key, xy[i]));
  }
  return {xy[0], xy[1]};
}

// A number in (lo, hi] (or [lo, hi] with `closed`), with its limits in the message.
double bounded(const TomlReader& r, const toml::table& t, std::string_view section, std::string_view key, double fallback,
               double lo, double hi, bool closed, const char* unit) {
  auto v = r.number(t, section, key, false);
  if (!v) return fallback;
  if (*v > hi || *v < lo || (!closed && *v == lo))
    r.fail(r.last(), fmt::format("{}.{} = {} is out of range ({} {} .. {} {})", section, key, *v, closed ? "from" : "above",
                                 lo, hi, unit));
  return *v;
}

}  // namespace

World load_world(const std::string& path) { return parse_world(read_toml_file(path, "world"), path); }

World parse_world(const std::string& text, const std::string& path) {
  const TomlReader r(path);
  const toml::table root = parse_toml(text, path, "world");
  r.only(root, "", {"world", "robot", "sensors", "wall", "goal"});
  World w;
  w.path = path;
  if (auto* t = r.section(root, "world", false)) {
    r.only(*t, "world", {"name"});
    if (auto* n = t->get("name")) {
      if (!n->is_string()) r.fail(n, "world.name must be a string");
      w.name = n->as_string()->get();
    }
  }
  if (w.name.empty()) w.name = std::filesystem::path(path).stem().string();

  const toml::table* robot = r.section(root, "robot", true);
  r.only(*robot, "robot", {"start", "heading_deg", "speed_m_s", "wheelbase_m", "steering_deg_per_servo_deg",
                           "straight_deg", "radius_m"});
  RobotGeometry& g = w.robot;
  g.start = point(r, *robot, "robot", "start", false);
  g.heading_deg = bounded(r, *robot, "robot", "heading_deg", 0, -360, 360, true, "°");
  g.speed_m_s = bounded(r, *robot, "robot", "speed_m_s", g.speed_m_s, 0, 10, false, "m/s");
  g.wheelbase_m = bounded(r, *robot, "robot", "wheelbase_m", g.wheelbase_m, 0, 10, false, "m");
  g.steering_deg_per_servo_deg =
      bounded(r, *robot, "robot", "steering_deg_per_servo_deg", g.steering_deg_per_servo_deg, 0, 1, false, "°/°");
  g.straight_given = robot->get("straight_deg") != nullptr;
  g.straight_deg = bounded(r, *robot, "robot", "straight_deg", g.straight_deg, 0, 360, true, "°");
  g.radius_m = bounded(r, *robot, "robot", "radius_m", g.radius_m, 0, 10, false, "m");

  if (auto* t = r.section(root, "sensors", false)) {
    r.only(*t, "sensors", {"angles_deg", "range_m", "beam_deg"});
    if (const toml::node* n = t->get("angles_deg")) {
      const toml::array* a = n->as_array();
      // the firmware reads six: s1..s3 its left side, s4..s6 its right
      if (!a || a->size() != 6) r.fail(n, "sensors.angles_deg must list six angles (s1..s6, left positive)");
      w.sensors.angles_deg.clear();
      for (const toml::node& e : *a) {
        double v = 0;
        if (auto i = e.as_integer()) v = static_cast<double>(i->get());
        else if (auto f = e.as_floating_point()) v = f->get();
        else r.fail(&e, "sensors.angles_deg must list numbers (degrees)");
        if (!std::isfinite(v) || std::fabs(v) > 180) r.fail(&e, fmt::format("sensors.angles_deg: {} is not -180..180", v));
        w.sensors.angles_deg.push_back(v);
      }
    }
    w.sensors.range_m = bounded(r, *t, "sensors", "range_m", w.sensors.range_m, 0, 100, false, "m");
    // a cone of 90° or more is no longer the meeting of two half-planes (geometry.cpp)
    w.sensors.beam_deg = bounded(r, *t, "sensors", "beam_deg", w.sensors.beam_deg, 0, 89.9, true, "°");
  }

  const toml::node* walls = root.get("wall");
  if (!walls) r.fail(nullptr, "a world needs at least one [[wall]] (from = [x, y], to = [x, y])");
  const toml::array* arr = walls->as_array();
  if (!arr) r.fail(walls, "walls are written [[wall]]");
  for (const toml::node& e : *arr) {
    const toml::table* t = e.as_table();
    if (!t) r.fail(&e, "walls are written [[wall]]");
    r.only(*t, "wall", {"from", "to"});
    Wall wall{point(r, *t, "wall", "from", true), point(r, *t, "wall", "to", true),
              static_cast<std::uint32_t>(t->source().begin.line)};
    if (wall.from.x == wall.to.x && wall.from.y == wall.to.y) r.fail(t, "a wall from a point to the same point");
    w.walls.push_back(wall);
  }

  const toml::table* goal = r.section(root, "goal", true);
  r.only(*goal, "goal", {"x_m", "timeout_s"});
  w.goal.line = static_cast<std::uint32_t>(goal->source().begin.line);
  w.goal.x_m = *r.number(*goal, "goal", "x_m", true);
  if (std::fabs(w.goal.x_m) > kFar) r.fail(r.last(), "goal.x_m is not within ±10 km");
  if (w.goal.x_m <= g.start.x) r.fail(r.last(), fmt::format("goal.x_m = {} is not ahead of the start's x = {}", w.goal.x_m, g.start.x));
  if (auto v = r.duration(*goal, "goal", "timeout_s", 1.0, false)) w.goal.timeout = *v;
  return w;
}

}  // namespace servoscope

#include "servoscope/world/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace servoscope {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

Vec2 sub(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
Vec2 lerp(Vec2 a, Vec2 b, double t) { return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}; }

// Where [p0, p1] crosses [a, b], as the parameter along [p0, p1]; -1 if
// they do not cross (collinear overlaps are caught by the end distances).
double crossing(Vec2 p0, Vec2 p1, Vec2 a, Vec2 b) {
  const Vec2 r = sub(p1, p0), s = sub(b, a);
  const double d = cross(r, s);
  if (d == 0) return -1;
  const double t = cross(sub(a, p0), s) / d, u = cross(sub(a, p0), r) / d;
  return t >= 0 && t <= 1 && u >= 0 && u <= 1 ? t : -1;
}

}  // namespace

Nearest nearest_on_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = sub(b, a);
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(dot(sub(p, a), ab) / len2, 0.0, 1.0) : 0.0;
  const Vec2 q = lerp(a, b, t);
  return {std::hypot(p.x - q.x, p.y - q.y), q, 0};
}

Nearest nearest_wall(Vec2 p, const std::vector<Wall>& walls) {
  Nearest best;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    Nearest n = nearest_on_segment(p, walls[i].from, walls[i].to);
    if (n.distance < best.distance) best = {n.distance, n.point, i};
  }
  return best;
}

SweptNearest nearest_wall_swept(Vec2 p0, Vec2 p1, const std::vector<Wall>& walls) {
  SweptNearest best;
  const Vec2 step = sub(p1, p0);
  const double step2 = dot(step, step);
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const Wall& w = walls[i];
    if (const double t = crossing(p0, p1, w.from, w.to); t >= 0) {
      best = {0, t, lerp(p0, p1, t), i};
      return best;  // nothing is nearer than touching
    }
    // apart, two segments are nearest at an end of one of them
    auto consider = [&](double d, double along, Vec2 on_wall) {
      if (d < best.distance) best = {d, along, on_wall, i};
    };
    const Nearest a = nearest_on_segment(p0, w.from, w.to), b = nearest_on_segment(p1, w.from, w.to);
    consider(a.distance, 0, a.point);
    consider(b.distance, 1, b.point);
    for (Vec2 e : {w.from, w.to}) {
      const double t = step2 > 0 ? std::clamp(dot(sub(e, p0), step) / step2, 0.0, 1.0) : 0.0;
      const Vec2 q = lerp(p0, p1, t);
      consider(std::hypot(e.x - q.x, e.y - q.y), t, e);
    }
  }
  return best;
}

double sensor_range(Vec2 p, double bearing_deg, double beam_deg, double range, const std::vector<Wall>& walls) {
  // The cone (half-angle below 90°) is where both of its edge rays' half-
  // planes meet: left of the right-hand edge and right of the left-hand one.
  const Vec2 right{std::cos((bearing_deg - beam_deg) * kDeg), std::sin((bearing_deg - beam_deg) * kDeg)};
  const Vec2 left{std::cos((bearing_deg + beam_deg) * kDeg), std::sin((bearing_deg + beam_deg) * kDeg)};
  double best = range;
  for (const Wall& w : walls) {
    // clip the wall to each half-plane: f(t) = f0 + t (f1 − f0) ≥ 0
    double t0 = 0, t1 = 1;
    const Vec2 a = sub(w.from, p), b = sub(w.to, p);
    for (const auto& f : {std::pair{cross(right, a), cross(right, b)}, std::pair{cross(a, left), cross(b, left)}}) {
      const double f0 = f.first, f1 = f.second;
      if (f0 < 0 && f1 < 0) {
        t0 = 1, t1 = 0;
      } else if (f0 < 0) {
        t0 = std::max(t0, f0 / (f0 - f1));
      } else if (f1 < 0) {
        t1 = std::min(t1, f0 / (f0 - f1));
      }
    }
    if (t0 > t1) continue;
    const Nearest n = nearest_on_segment(p, lerp(w.from, w.to, t0), lerp(w.from, w.to, t1));
    best = std::min(best, n.distance);
  }
  return best;
}

double steering_of_horn(const RobotGeometry& robot, double horn_deg) {
  // a horn above straight ahead steers right: negative, as angles go
  return -(horn_deg - robot.straight_deg) * robot.steering_deg_per_servo_deg;
}

Pose bicycle_step(const RobotGeometry& robot, const Pose& pose, double steering_deg, double dt) {
  const double theta = pose.heading_deg * kDeg, dist = robot.speed_m_s * dt;
  const double curvature = std::tan(steering_deg * kDeg) / robot.wheelbase_m;  // 1/m, left positive
  Pose next = pose;
  if (std::fabs(curvature * dist) < 1e-12) {
    next.at = {pose.at.x + dist * std::cos(theta), pose.at.y + dist * std::sin(theta)};
    return next;
  }
  const double turn = curvature * dist, radius = 1 / curvature;
  next.at = {pose.at.x + radius * (std::sin(theta + turn) - std::sin(theta)),
             pose.at.y - radius * (std::cos(theta + turn) - std::cos(theta))};
  next.heading_deg = std::remainder(pose.heading_deg + turn / kDeg, 360.0);
  return next;
}

}  // namespace servoscope

// The corridor's geometry: distances from the robot to the walls, what a
// range sensor's cone sees, and the robot's motion by the kinematic bicycle
// model. Plain plane geometry, exact up to double rounding; the loop and
// the displacement rules share it, so what the firmware was told and what
// it is judged on are one computation.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_WORLD
#include "servoscope/base/stage.hpp"
#include <cstddef>
#include <limits>
#include <vector>

#include "servoscope/world/world.hpp"

namespace servoscope {

// The least distance from p to the segment [a, b], and the nearest point.
struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  Vec2 point;
  std::size_t wall = 0;  // index into the walls
};
Nearest nearest_on_segment(Vec2 p, Vec2 a, Vec2 b);
// The nearest wall to p (distance infinity when there are none).
Nearest nearest_wall(Vec2 p, const std::vector<Wall>& walls);
// The least distance between the segments [p0, p1] (the robot's centre over
// one step) and a wall: where along the step it is least (0..1) too.
struct SweptNearest {
  double distance = std::numeric_limits<double>::infinity();
  double along = 0;  // 0 = at p0, 1 = at p1
  Vec2 point;        // on the wall
  std::size_t wall = 0;
};
SweptNearest nearest_wall_swept(Vec2 p0, Vec2 p1, const std::vector<Wall>& walls);

// What a range sensor at p pointing at `bearing_deg` (absolute, counter-
// clockwise from +x) reads: the distance to the nearest point of any wall
// inside its cone of half-angle `beam_deg` (below 90°), or `range` when
// none lies within range — as an ultrasonic ranger answers the first echo.
double sensor_range(Vec2 p, double bearing_deg, double beam_deg, double range, const std::vector<Wall>& walls);

// The robot's pose: its centre and heading (degrees, counter-clockwise
// from +x).
struct Pose {
  Vec2 at;
  double heading_deg = 0;
};
// The steering angle (degrees, left positive) the horn's angle gives.
double steering_of_horn(const RobotGeometry& robot, double horn_deg);
// One step of `dt` seconds at the robot's speed with the steering held:
// the kinematic bicycle model, integrated exactly (an arc of radius
// wheelbase / tan(steering), or a straight line).
Pose bicycle_step(const RobotGeometry& robot, const Pose& pose, double steering_deg, double dt);

}  // namespace servoscope

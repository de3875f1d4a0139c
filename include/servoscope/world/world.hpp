// The corridor a simulated robot drives in (docs/corridor.md): its walls,
// the robot's geometry and speed, its six range sensors and the goal. Read
// from a world file (check/world_file.hpp); used by the corridor loop
// (scripts/corridor), which moves the robot, and by the displacement rules,
// which judge where it went. Lengths in metres, angles in degrees: the
// world is continuous; its times are ticks like every other time.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_WORLD
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <string>
#include <vector>

#include "servoscope/base/time.hpp"

namespace servoscope {

struct Vec2 {
  double x = 0, y = 0;
};

struct Wall {
  Vec2 from, to;
  std::uint32_t line = 0;  // its [[wall]] table's line in the world file
};

struct RobotGeometry {
  Vec2 start;
  double heading_deg = 0;  // 0 = along +x, counter-clockwise positive
  double speed_m_s = 0.3;  // constant: the firmware drives only the steering
  double wheelbase_m = 0.20;
  // The steering from the horn: (horn − straight_deg) × this, a horn above
  // straight_deg steering to the right (the seed's state 5, 160°, "turns
  // too much to the right").
  double steering_deg_per_servo_deg = 0.5;
  // The horn angle that steers straight ahead. Not given: the servo's mid
  // angle (the loop takes it from the spec: 90° for a 0..180° hobby servo,
  // 150° for an AX-12A's 0..300°).
  double straight_deg = 90;
  bool straight_given = false;
  double radius_m = 0.12;  // the footprint a collision is judged with
};

struct RangeSensors {
  // s1..s6 from the heading, left positive (s1..s3 the left side, as the
  // firmware reads them)
  std::vector<double> angles_deg{90, 45, 15, -15, -45, -90};
  double range_m = 4.0;  // no wall in the cone within this: the sensor reads range_m
  double beam_deg = 15;  // the cone's half-angle; a sensor reads the nearest wall in it
};

struct Goal {
  double x_m = 0;        // the run succeeds when the robot's centre passes this x
  Femtos timeout = 60'000'000'000'000'000;  // 60 s
  std::uint32_t line = 0;
};

struct World {
  std::string path;  // the file it was read from
  std::string name;  // [world].name, for the reports ("" = the file's name)
  RobotGeometry robot;
  RangeSensors sensors;
  std::vector<Wall> walls;
  Goal goal;
};

}  // namespace servoscope

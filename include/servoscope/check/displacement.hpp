// Where the robot went: its track (the capture's robot.x_m and robot.y_m,
// as scripts/corridor writes them) against the world's walls and goal.
//   collision   the footprint (robot.radius_m) touches a wall: each contact
//               once, with its time and place
//   clearance   the least distance from the footprint to a wall is below
//               the spec's [displacement].min_clearance_m
//   progress    the robot's centre has not passed goal.x_m by the goal's
//               timeout (from the track's first pose); a track that ends
//               sooner, short of the goal, cannot tell: not judged
// Between two poses the robot is taken to move in a straight line, and the
// distances are exact for that line (a 1 ms step at 0.3 m/s is 0.3 mm; the
// arc's chord departs from it by nanometres). A track the loop wrote is the
// bicycle model's prediction, not a measurement: the reports say so.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_CHECK
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "servoscope/base/time.hpp"
#include "servoscope/world/world.hpp"

namespace servoscope {

// One pose of the track as a plot draws it, with the Para-analyzer state in
// force (-1: no state source).
struct TrackPoint {
  Tick t = 0;
  Vec2 at;
  int state = -1;
};
inline constexpr std::size_t kMaxTrackPoints = 4096;

struct DisplacementFigures {
  std::string world, world_file;  // its name, and the file it came from
  std::string x_signal, y_signal; // the capture's variables the track came from
  std::uint64_t poses = 0;
  Tick first = 0, last = 0;       // the track's first and last pose
  Vec2 start, end;
  double travelled_m = 0;
  double least_clearance_m = std::numeric_limits<double>::infinity();  // footprint to wall; ≤ 0 touching
  Tick least_at = 0;
  Vec2 least_where;
  std::uint32_t least_wall_line = 0;
  std::uint64_t contacts = 0;     // separate stretches touching a wall
  Tick touching = 0;              // time spent touching
  std::optional<Tick> goal_at;    // when the centre passed goal.x_m
  double goal_x_m = 0;
  Femtos timeout = 0;
  std::optional<double> min_clearance_m;  // the spec's limit (none: reported, not judged)
  double radius_m = 0;
  // For the path plot: the walls, and the track reduced to at most
  // kMaxTrackPoints poses evenly spaced in steps (every pose while it fits,
  // then every second, fourth, …), the last pose always among them.
  std::vector<Wall> walls;
  std::vector<TrackPoint> points;
  std::uint64_t stride = 1;
  std::string state_signal;  // where the points' states came from ("" = none)
};

}  // namespace servoscope

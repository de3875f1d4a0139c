// The corridor's geometry and the world file, against plane geometry done
// by hand: what a sensor's cone sees of a wall, the bicycle model's circle,
// the nearest approach of a step to a wall; and the world file's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/check/world_file.hpp"
#include "servoscope/world/geometry.hpp"

using namespace servoscope;

namespace {
constexpr double kPi = std::numbers::pi;
const std::vector<Wall> kCorridor{{{-10, 0.6}, {10, 0.6}, 1}, {{-10, -0.6}, {10, -0.6}, 2}};
}  // namespace

TEST(Sensor, SeesTheNearestPointOfAWallInItsCone) {
  // left, square on to the wall: the perpendicular, 0.6 m
  EXPECT_NEAR(sensor_range({0, 0}, 90, 15, 4, kCorridor), 0.6, 1e-12);
  // 45° with a 15° half-angle: the cone spans 30°..60° from the heading;
  // the nearest of the wall within it is on the 60° edge, 0.6 / sin 60°
  EXPECT_NEAR(sensor_range({0, 0}, 45, 15, 4, kCorridor), 0.6 / std::sin(60 * kPi / 180), 1e-12);
  // 15°: the cone spans 0°..30°, the nearest on the 30° edge, 1.2 m
  EXPECT_NEAR(sensor_range({0, 0}, 15, 15, 4, kCorridor), 1.2, 1e-12);
  EXPECT_NEAR(sensor_range({0, 0}, -45, 15, 4, kCorridor), 0.6 / std::sin(60 * kPi / 180), 1e-12);
  // along the corridor the walls lie outside a 15° cone (they meet it only
  // beyond 0.6 / tan 15° = 2.24 m): the nearest point is there
  EXPECT_NEAR(sensor_range({0, 0}, 0, 15, 4, kCorridor), 0.6 / std::sin(15 * kPi / 180), 1e-12);
  // beyond range: the range
  EXPECT_DOUBLE_EQ(sensor_range({0, 0}, 0, 15, 2, kCorridor), 2.0);
  // a wall behind the sensor is not seen
  const std::vector<Wall> behind{{{-1, -5}, {-1, 5}, 1}};
  EXPECT_DOUBLE_EQ(sensor_range({0, 0}, 0, 15, 4, behind), 4.0);
  // a wall across the way, 3 m ahead: square on, 3 m
  const std::vector<Wall> ahead{{{3, -5}, {3, 5}, 1}};
  EXPECT_NEAR(sensor_range({0, 0}, 0, 15, 4, ahead), 3.0, 1e-12);
}

TEST(Bicycle, ConstantSteeringDrivesACircleOfWheelbaseOverTanDelta) {
  RobotGeometry g;
  g.speed_m_s = 0.3, g.wheelbase_m = 0.2;
  const double delta = 20, radius = 0.2 / std::tan(delta * kPi / 180);
  Pose p;
  const double dt = 0.001, lap = 2 * kPi * radius / 0.3;
  const int steps = static_cast<int>(std::round(lap / dt));
  double y_max = 0;
  for (int i = 0; i < steps; ++i) {
    p = bicycle_step(g, p, delta, dt);
    y_max = std::max(y_max, p.at.y);
  }
  // a left turn: the centre of the circle at (0, R); across it at 2R
  EXPECT_NEAR(y_max, 2 * radius, 1e-6);
  // back where it began after one lap (to the step's rounding of the lap)
  EXPECT_NEAR(std::hypot(p.at.x, p.at.y), 0, 0.3 * dt);
  // the horn steers: 90° straight, above it to the right
  EXPECT_DOUBLE_EQ(steering_of_horn(g, 90), 0);
  EXPECT_DOUBLE_EQ(steering_of_horn(g, 160), -35);
  EXPECT_DOUBLE_EQ(steering_of_horn(g, 30), 30);
  const Pose straight = bicycle_step(g, Pose{{1, 2}, 90}, 0, 2);
  EXPECT_NEAR(straight.at.x, 1, 1e-12);
  EXPECT_NEAR(straight.at.y, 2.6, 1e-12);
}

TEST(Swept, AStepIsNearestAWallWhereItPassesClosest) {
  // a step from (0, 0) to (2, 0) past the corner of a wall at (1, 0.5)
  const std::vector<Wall> w{{{1, 0.5}, {1, 3}, 7}};
  const SweptNearest s = nearest_wall_swept({0, 0}, {2, 0}, w);
  EXPECT_NEAR(s.distance, 0.5, 1e-12);
  EXPECT_NEAR(s.along, 0.5, 1e-12);
  // crossing a wall: 0, where it crosses
  const std::vector<Wall> across{{{1.5, -1}, {1.5, 1}, 8}};
  const SweptNearest c = nearest_wall_swept({0, 0}, {2, 0}, across);
  EXPECT_EQ(c.distance, 0);
  EXPECT_NEAR(c.along, 0.75, 1e-12);
}

namespace {
std::string located(const std::string& text) {
  try {
    parse_world(text, "w.toml");
  } catch (const InputError& e) {
    return format_location(e.where()) + ": " + e.message();
  }
  return "accepted";
}
const char* kGoal = "[goal]\nx_m = 5\n";
const char* kWall = "[[wall]]\nfrom = [0, 1]\nto = [5, 1]\n";
}  // namespace

TEST(WorldFile, ReadsTheIssuesExampleAndRefusesWhatIsNotAWorld) {
  const World w = parse_world(std::string("[robot]\nstart = [0.5, -0.25]\nheading_deg = 10\n") + kWall + kGoal, "w.toml");
  EXPECT_EQ(w.robot.start.x, 0.5);
  EXPECT_EQ(w.robot.start.y, -0.25);
  EXPECT_EQ(w.robot.heading_deg, 10);
  ASSERT_EQ(w.walls.size(), 1u);
  EXPECT_EQ(w.walls[0].line, 4u);
  EXPECT_EQ(w.sensors.angles_deg.size(), 6u);
  EXPECT_EQ(w.goal.timeout, 60'000'000'000'000'000);
  EXPECT_EQ(w.name, "w");

  EXPECT_EQ(located(std::string("[robot]\nradius = 1\n") + kWall + kGoal).substr(0, 9), "w.toml:2:");
  EXPECT_NE(located(std::string("[robot]\n") + kGoal).find("at least one [[wall]]"), std::string::npos);
  EXPECT_NE(located(std::string("[robot]\n[sensors]\nbeam_deg = 90\n") + kWall + kGoal).find("w.toml:3:"), std::string::npos);
  EXPECT_NE(located(std::string("[robot]\n[sensors]\nangles_deg = [1, 2]\n") + kWall + kGoal).find("six angles"),
            std::string::npos);
  EXPECT_NE(located(std::string("[robot]\nstart = [6, 0]\n") + kWall + kGoal).find("not ahead of the start"),
            std::string::npos);
  EXPECT_NE(located(std::string("[robot]\n[[wall]]\nfrom = [1, 1]\nto = [1, 1]\n") + kGoal).find("the same point"),
            std::string::npos);
  EXPECT_NE(located(std::string("[robot]\nspeed_m_s = 0\n") + kWall + kGoal).find("out of range"), std::string::npos);
  EXPECT_NE(located(std::string("[robot]\n") + kWall).find("missing section [goal]"), std::string::npos);
}

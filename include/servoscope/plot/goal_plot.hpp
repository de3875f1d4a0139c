// A Dynamixel servo's goal positions against time, in degrees: the goals as
// written (reduced per column, as the pulse plots are), each state's
// commanded angle drawn over the time the state was in force, the angle
// limits and their end zones, and every violation marked with its rule.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_PLOT
#include "servoscope/base/stage.hpp"
#include <string>
#include <vector>

#include "servoscope/check/serial_check.hpp"
#include "servoscope/plot/plot_data.hpp"

namespace servoscope {

// Listens to a serial check and keeps what the plot draws, in bounded memory.
class GoalRecorder final : public SerialListener {
 public:
  explicit GoalRecorder(std::size_t columns = 1000) : goals(columns) {}
  void on_start(const SerialCapture& c) override { timescale = c.timescale; }
  void on_state(Tick t, int state) override;
  void on_packet(const dxl::Packet&, int) override {}
  void on_goal(const dxl::GoalWrite& g, int state) override;

  Timescale timescale;
  MinMaxSeries goals;  // position units (drawn in degrees by the spec's map)
  std::vector<StateSegment> segments;
  bool segments_truncated = false;
  Tick first = -1, last = 0;
};

// Draws the goal timeline into `out` (.svg, .png, .pdf). Throws PlotError.
void render_goal_timeline(const SerialResult& r, const GoalRecorder& rec, const Spec& spec, const std::string& out);

}  // namespace servoscope

// `check` with a spec that has [dynamixel]: the serial servo's route.
#pragma once
#include <string>
#include <vector>

#include "servoscope/check/spec.hpp"

namespace servoscope::cli {

struct SerialCheckRequest {
  SerialCheckRequest(const std::vector<std::string>& f, const Spec& s) : files(f), spec(s) {}
  const std::vector<std::string>& files;
  const Spec& spec;
  std::string signal, rx, format, state_signal, json, junit, summary, html, plot_dir;
  const World* world = nullptr;  // --world: the robot's track too
  bool annotate = false;
  std::size_t max_violations = 1000, max_lines = 10;
  bool quiet = false;
};
int run_serial_check(const SerialCheckRequest& q);
// "1M", "57600", "115.2k", "1000000 bd" → baud; throws a usage error.
double parse_baud(const std::string& text, const char* option);

}  // namespace servoscope::cli

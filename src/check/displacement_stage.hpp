// Internal to the check stage: the robot's track judged against a world
// (displacement.hpp), from a second read of the capture: only the pose's
// two variables are followed.
#pragma once
#include <string>

#include "servoscope/check/analysis.hpp"

namespace servoscope {

// Adds the track's figures and the collision, clearance and progress
// verdicts to `r`. Throws InputError when the capture carries no pose.
void judge_displacement(FileResult& r, const std::string& file, const AnalysisOptions& options);

}  // namespace servoscope

// Internal to the reports: the robot's track as JSON (the schemas' `track`),
// the same object in a pulse check's result and a bus check's; and the
// track's rules on their own, for a bus check, whose rule list is the bus's.
#pragma once
#include <nlohmann/json.hpp>

#include "servoscope/check/analysis.hpp"

namespace servoscope {

nlohmann::json track_json(const FileResult& r);
// The violation fields of the track's rules (where_m, world_line, …), added to `e`.
void track_violation_json(const Violation& v, nlohmann::json& e);
// A bus check's track: the figures, and its own verdict, rules, counts and
// violations (each with its message).
nlohmann::json track_rules_json(const FileResult& r);

}  // namespace servoscope

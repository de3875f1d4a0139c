// `servoscope diff`'s reports: text, JSON, JUnit and GitHub annotations of
// the figure-by-figure comparison of two runs (check/diff.hpp).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_REPORT
#include "servoscope/base/stage.hpp"
#include <ostream>
#include <string>
#include <vector>

#include "servoscope/check/diff.hpp"

namespace servoscope {

void write_diff_text(std::ostream& out, const std::vector<SignalDiff>& diffs, bool all_figures);
std::string json_diff(const std::vector<SignalDiff>& diffs);
void write_diff_junit(std::ostream& out, const std::vector<SignalDiff>& diffs);
void write_diff_annotations(std::ostream& out, const std::vector<SignalDiff>& diffs, const std::string& workspace);

}  // namespace servoscope

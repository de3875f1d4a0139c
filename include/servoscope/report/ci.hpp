// Reports for CI systems beyond JUnit: GitHub Actions workflow commands
// (annotations on the capture's line in a pull request) and a Markdown
// verdict table for the step summary ($GITHUB_STEP_SUMMARY).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_REPORT
#include "servoscope/base/stage.hpp"
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/report/report.hpp"

namespace servoscope {

struct AnnotationOptions {
  // GitHub shows at most 10 annotations of each kind per step; the rest are
  // dropped silently, so servoscope chooses which ten.
  std::size_t max_per_kind = 10;
  std::string workspace;  // $GITHUB_WORKSPACE: absolute paths under it are made relative, as GitHub wants
};

// One workflow command: "::error file=F,line=L,col=C,title=T::message", its
// properties and message escaped as the Actions toolkit does. `kind` is
// error, warning or notice; a location without a file is left out.
std::string github_command(std::string_view kind, const Location& at, std::string_view title, std::string_view message,
                           std::string_view workspace = {});

// The annotations of a check: a file that could not be read, then the first
// violation of each rule of each signal (the largest excess over its limit
// first), then the other violations by excess, as errors; uncertain evidence
// as warnings; rules that could not be judged as notices; and one summary of
// the counts, all within `max_per_kind` of each kind.
void write_github_annotations(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& spec,
                              const AnnotationOptions& options);

// A Markdown verdict: a table of every signal (verdict, pulses, widths,
// period, violations), one of every rule of every signal, and, where the
// states are known, one of every state.
void write_markdown_summary(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& spec);

}  // namespace servoscope

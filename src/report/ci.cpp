#include "servoscope/report/ci.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "servoscope/para/para.hpp"

namespace servoscope {
namespace {

// The Actions toolkit's escaping: a message may hold anything but % and line
// ends; a property (file, title) not ':' and ',' either.
std::string escape_data(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '%') out += "%25";
    else if (c == '\r') out += "%0D";
    else if (c == '\n') out += "%0A";
    else out += c;
  }
  return out;
}
std::string escape_property(std::string_view s) {
  std::string out;
  for (char c : escape_data(s)) {
    if (c == ':') out += "%3A";
    else if (c == ',') out += "%2C";
    else out += c;
  }
  return out;
}

std::string signal_title(const FileResult& r) { return r.signal.empty() ? r.file : r.signal; }

// How far a violation lies beyond its limit, as a fraction of the limit: the
// order in which the few annotations GitHub shows are spent. A signal with
// no pulse, or a state that is not the Para-analyzer's, outranks any width.
double excess(const FileResult& r, const Violation& v) {
  if (v.rule == Rule::signal) return std::numeric_limits<double>::infinity();
  if (v.relation == '!' || v.rule == Rule::para_state) return 1.0;
  if (v.limit <= 0) return 0;
  const double measured = r.timescale.seconds(v.measured);
  const double limit = seconds_from_femtos(v.limit);
  return std::fabs(measured - limit) / limit;
}

// "pulse-width 2.503 ms > 2.020 ms at 1.900030 s": violation_line without
// its "file:line: violation: " (the annotation carries the place).
std::string violation_text(const FileResult& r, const Violation& v) {
  std::string line = violation_line(r, v);
  const auto at = line.find(": violation: ");
  return at == std::string::npos ? line : line.substr(at + 13);
}

// Markdown table cells hold no '|' nor line breaks.
std::string cell(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::string github_command(std::string_view kind, const Location& at, std::string_view title, std::string_view message,
                           std::string_view workspace) {
  std::string props;
  auto add = [&](std::string_view key, std::string_view value) {
    props += fmt::format("{}{}={}", props.empty() ? " " : ",", key, escape_property(value));
  };
  std::string_view file = at.file;
  if (!workspace.empty() && file.size() > workspace.size() + 1 && file.starts_with(workspace) && file[workspace.size()] == '/')
    file.remove_prefix(workspace.size() + 1);
  const bool real_file = !file.empty() && file != "<stdin>";
  if (real_file) add("file", file);
  if (real_file && at.line) add("line", std::to_string(at.line));
  if (real_file && at.line && at.col) add("col", std::to_string(at.col));
  if (!title.empty()) add("title", title);
  return fmt::format("::{}{}::{}\n", kind, props, escape_data(message));
}

void write_github_annotations(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& spec,
                              const AnnotationOptions& options) {
  (void)spec;
  const std::string_view ws = options.workspace;
  std::size_t errors_read = 0, failed = 0, uncertain = 0, passed = 0;
  std::uint64_t violations = 0;
  std::array<std::uint64_t, kRuleCount> totals{};
  for (const auto& o : outcomes) {
    if (!o.result) {
      ++errors_read;
      continue;
    }
    const FileResult& r = *o.result;
    (r.verdict() == "pass" ? passed : r.verdict() == "fail" ? failed : uncertain) += 1;
    violations += r.violations.total();
    for (std::size_t i = 0; i < kRuleCount; ++i) totals[i] += r.violations.count(static_cast<Rule>(i));
  }
  const bool summary_is_error = errors_read || failed;

  // errors: what could not be read, then the first of each rule, then the rest
  struct Pick {
    const FileResult* r;
    const Violation* v;
    double excess;
  };
  std::vector<Pick> firsts, rest;
  for (const auto& o : outcomes) {
    if (!o.result) continue;
    std::array<bool, kRuleCount> seen{};
    for (const Violation& v : o.result->violations.kept()) {
      auto& s = seen[static_cast<std::size_t>(v.rule)];
      (s ? rest : firsts).push_back({&*o.result, &v, excess(*o.result, v)});
      s = true;
    }
  }
  auto by_excess = [](const Pick& a, const Pick& b) { return a.excess > b.excess; };
  std::stable_sort(firsts.begin(), firsts.end(), by_excess);
  std::stable_sort(rest.begin(), rest.end(), by_excess);
  // the summary takes one place of its kind
  auto less_one = [&](bool b) { return b && options.max_per_kind > 0 ? options.max_per_kind - 1 : options.max_per_kind; };
  const std::size_t budget = less_one(summary_is_error);
  std::size_t shown = 0;
  for (const auto& o : outcomes) {
    if (o.result || shown >= budget) continue;
    const Location at = o.error_at.file.empty() ? Location{o.file, 0, 0} : o.error_at;
    out << github_command("error", at, "servoscope: cannot read", o.error_message.empty() ? o.error : o.error_message, ws);
    ++shown;
  }
  std::size_t violations_shown = 0;
  for (const auto* list : {&firsts, &rest})
    for (const Pick& p : *list) {
      if (shown >= budget) break;
      out << github_command("error", {p.r->file, p.v->line, 0},
                            fmt::format("servoscope: {} ({})", rule_name(p.v->rule), signal_title(*p.r)),
                            violation_text(*p.r, *p.v), ws);
      ++shown, ++violations_shown;
    }

  // warnings: evidence that cannot carry a verdict, the first doubt of each signal
  std::size_t warned = 0;
  const std::size_t warn_budget = less_one(!summary_is_error && uncertain);
  for (const auto& o : outcomes) {
    if (!o.result || o.result->doubts.empty() || warned >= warn_budget) continue;
    const FileResult& r = *o.result;
    const auto& d = r.doubts.front();
    out << github_command("warning", {r.file, d.line, 0}, fmt::format("servoscope: UNCERTAIN {} ({})", d.figure, signal_title(r)),
                          d.reason + (r.doubts.size() > 1 ? fmt::format(" (and {} more doubts)", r.doubts.size() - 1) : ""), ws);
    ++warned;
  }
  // notices: what could not be judged, said rather than passed
  std::size_t noted = 0;
  const std::size_t note_budget = less_one(!summary_is_error && !uncertain);
  for (const auto& o : outcomes) {
    if (!o.result) continue;
    const FileResult& r = *o.result;
    for (std::size_t i = 0; i < kRuleCount && noted < note_budget; ++i)
      if (!r.not_judged[i].empty()) {
        out << github_command("notice", {r.file, 0, 0},
                              fmt::format("servoscope: {} not judged ({})", rule_name(static_cast<Rule>(i)), signal_title(r)),
                              r.not_judged[i], ws);
        ++noted;
      }
  }

  // the summary: every count, and how many of them the annotations show
  std::string counts;
  for (std::size_t i = 0; i < kRuleCount; ++i)
    if (totals[i]) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", rule_name(static_cast<Rule>(i)), totals[i]);
  const std::size_t results = passed + failed + uncertain;
  const std::string tally = fmt::format("{} of {} signal{} passed, {} failed, {} uncertain{}", passed, results,
                                        results == 1 ? "" : "s", failed, uncertain,
                                        errors_read ? fmt::format(", {} could not be read", errors_read) : "");
  if (summary_is_error) {
    out << github_command("error", {}, "servoscope: FAIL",
                          violations ? fmt::format("{}; {} violation{} ({}); {} shown as annotations, every one in the "
                                                   "text, JSON and JUnit reports",
                                                   tally, violations, violations == 1 ? "" : "s", counts, violations_shown)
                                     : tally,
                          ws);
  } else if (uncertain) {
    out << github_command("warning", {}, "servoscope: UNCERTAIN",
                          tally + ": the evidence of the uncertain ones cannot carry a verdict (see the warnings)", ws);
  } else {
    out << github_command("notice", {}, "servoscope: PASS", tally, ws);
  }
}

void write_markdown_summary(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& spec) {
  std::size_t passed = 0, failed = 0, uncertain = 0, errors = 0;
  for (const auto& o : outcomes) {
    if (!o.result) ++errors;
    else (o.result->verdict() == "pass" ? passed : o.result->verdict() == "fail" ? failed : uncertain) += 1;
  }
  const std::string overall = errors || failed ? "FAIL" : uncertain ? "UNCERTAIN" : "PASS";
  out << fmt::format("### servoscope: {}\n\n", overall);
  out << fmt::format("{} signal{}: {} passed, {} failed, {} uncertain{}.\n\n", outcomes.size(), outcomes.size() == 1 ? "" : "s",
                     passed, failed, uncertain, errors ? fmt::format(", {} could not be read", errors) : "");
  out << "| capture | signal | spec | verdict | pulses | width min | width max | period mean | violations |\n"
         "|---|---|---|---|--:|--:|--:|--:|---|\n";
  for (const auto& o : outcomes) {
    if (!o.result) {
      out << fmt::format("| {} | | | ERROR | | | | | {} |\n", cell(o.file), cell(o.error_message.empty() ? o.error : o.error_message));
      continue;
    }
    const FileResult& r = *o.result;
    const Spec& s = o.spec_or(spec);
    const auto& ts = r.timescale;
    auto d = [&](double sec) { return format_file_duration(r, sec); };
    out << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", cell(r.file), cell(r.signal),
                       cell(s.name.empty() ? s.path : s.name), verdict_word(r), r.pulses(),
                       r.width.count() ? d(ts.seconds(r.width.min())) : "-", r.width.count() ? d(ts.seconds(r.width.max())) : "-",
                       r.period.count() ? d(ts.seconds_f(r.period.mean())) : "-", cell(rule_counts(r)));
  }
  if (outcomes.size() > 1) {
    // a rule a row over all the signals: who failed it, who could not be
    // judged, and how many passed (18 servos' passes are one number, not 90 rows)
    out << "\n| rule | verdict | signals |\n|---|---|---|\n";
    for (std::size_t i = 0; i < kRuleCount; ++i) {
      const Rule rule = static_cast<Rule>(i);
      std::size_t judged = 0, pass = 0;
      std::string bad, unjudged;
      for (const auto& o : outcomes) {
        if (!o.result) continue;
        const FileResult& r = *o.result;
        const std::string who = outcome_label(outcomes, o);
        if (!r.not_judged[i].empty()) {
          unjudged += fmt::format("{}{}: not judged, {}", unjudged.empty() ? "" : "; ", who, r.not_judged[i]);
          continue;
        }
        if (!r.checked[i]) continue;
        ++judged;
        if (const auto n = r.violations.count(rule)) bad += fmt::format("{}{} ({} violation{})", bad.empty() ? "" : ", ", who, n, n == 1 ? "" : "s");
        else ++pass;
      }
      if (!judged && unjudged.empty()) continue;
      std::string said = bad.empty() ? fmt::format("all {} passed", judged)
                                     : fmt::format("{}; {} passed", bad, pass);
      if (!unjudged.empty()) said += (judged ? "; " : "") + unjudged;
      out << fmt::format("| {} | {} | {} |\n", rule_name(rule), bad.empty() ? (judged ? "pass" : "not judged") : "FAIL", cell(said));
    }
    for (const auto& o : outcomes)
      if (o.result)
        for (const auto& dbt : o.result->doubts)
          out << fmt::format("| {} | UNCERTAIN | {}: {} |\n", cell(dbt.figure), cell(outcome_label(outcomes, o)), cell(dbt.reason));
  } else {
  out << "\n| capture | signal | rule | verdict |\n|---|---|---|---|\n";
  for (const auto& o : outcomes) {
    if (!o.result) continue;
    const FileResult& r = *o.result;
    for (std::size_t i = 0; i < kRuleCount; ++i) {
      const Rule rule = static_cast<Rule>(i);
      std::string v;
      if (!r.not_judged[i].empty()) v = "not judged: " + r.not_judged[i];
      else if (!r.checked[i] && is_optional_rule(rule)) continue;
      else if (!r.checked[i]) v = "not in spec";
      else if (const auto n = r.violations.count(rule)) v = fmt::format("FAIL ({} violation{})", n, n == 1 ? "" : "s");
      else v = "pass";
      out << fmt::format("| {} | {} | {} | {} |\n", cell(r.file), cell(r.signal), rule_name(rule), cell(v));
    }
    for (const auto& dbt : r.doubts)
      out << fmt::format("| {} | {} | {} | UNCERTAIN: {} |\n", cell(r.file), cell(r.signal), cell(dbt.figure), cell(dbt.reason));
  }
  }
  // the horn model's figures: one line a signal, said to be predicted
  for (const auto& o : outcomes) {
    if (o.result && o.result->horn)
      out << fmt::format("\n**{} {}**, horn: {}\n", cell(o.result->file), cell(o.result->signal), cell(horn_text(*o.result)));
    if (o.result && o.result->displacement)
      out << fmt::format("\n**{} {}**, track: {}\n", cell(o.result->file), cell(o.result->signal), cell(track_text(*o.result)));
  }
  for (const auto& o : outcomes) {
    if (!o.result || o.result->state_source.empty()) continue;
    const FileResult& r = *o.result;
    const auto& ts = r.timescale;
    const bool horn = r.horn.has_value();
    out << fmt::format("\n**{} {}**: states from {}\n\n| state | | judged | mean width | violations |{}\n|--:|---|--:|--:|--:|{}\n",
                       cell(r.file), cell(r.signal), cell(r.state_source), horn ? " horn settles (model) |" : "",
                       horn ? "--:|" : "");
    for (int st = 0; st <= 12; ++st) {
      const DurationStats& w = r.state_widths[static_cast<std::size_t>(st)];
      const auto bad = r.violations.count_in_state(st);
      if (w.count() == 0 && bad == 0) continue;
      out << fmt::format("| {} | {} | {} | {} | {} |{}\n", st, cell(para::state_symbol(st)), w.count(),
                         w.count() ? format_file_duration(r, ts.seconds_f(w.mean())) : "-", bad,
                         horn ? " " + cell(horn_settling_text(r, st)) + " |" : "");
    }
  }
  out << "\n";
}

}  // namespace servoscope

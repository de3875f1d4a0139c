#include <fmt/format.h>

#include <functional>

#include "servoscope/para/para.hpp"
#include "servoscope/report/report.hpp"

namespace servoscope {

namespace {


constexpr std::size_t kFirst = 10;  // violations quoted in a failure


// One testcase: passed, skipped, or failed with the first violations quoted.
// A file's suite and classname: the file and the signal, so that runs on
// several pins of one capture stay apart in a CI's test history.
std::string suite_name(const FileResult& r) { return r.signal.empty() ? r.file : r.file + ":" + r.signal; }


// Seconds as JUnit has them. Every rule of a signal is judged in the same
// pass, so a testcase's time is its suite's shared evenly, not measured apart.
std::string junit_time(double s) { return fmt::format("{:.6f}", s); }

void testcase(std::ostream& out, const FileResult& r, const std::string& name, double seconds, bool checked, std::uint64_t n,
              const std::function<bool(const Violation&)>& mine, std::string_view type, std::string_view not_judged = {}) {
  out << fmt::format("    <testcase classname=\"{}\" name=\"{}\" file=\"{}\" time=\"{}\"", xml_escape(suite_name(r)),
                     xml_escape(name), xml_escape(r.file), junit_time(seconds));
  if (!checked) {
    out << fmt::format(">\n      <skipped message=\"{}\"/>\n    </testcase>\n",
                       not_judged.empty() ? std::string("rule not in the spec") : xml_escape("not judged: " + std::string(not_judged)));
    return;
  }
  if (n == 0) {
    out << "/>\n";
    return;
  }
  std::string body, first;
  std::size_t quoted = 0;
  for (auto& v : r.violations.kept()) {
    if (!mine(v)) continue;
    std::string line = violation_line(r, v);
    if (first.empty()) first = line;
    if (quoted++ < kFirst) body += line + "\n";
  }
  if (n > std::min<std::size_t>(quoted, kFirst)) body += fmt::format("… {} violations in all\n", n);
  out << fmt::format(">\n      <failure type=\"{}\" message=\"{} violation{}; first: {}\">{}</failure>\n    </testcase>\n",
                     type, n, n == 1 ? "" : "s", xml_escape(first), xml_escape(body));
}

// The rules judged per state.
constexpr Rule kStateRules[] = {Rule::pulse_width, Rule::state_width, Rule::state_latency, Rule::end_dwell};

// A state has testcases when the spec names it or a pulse was counted in it.
bool state_listed(const FileResult& r, const Spec& spec, int s) {
  const auto i = static_cast<std::size_t>(s);
  return spec.state(s) || r.state_widths[i].count() || r.state_settling[i].count();
}

}  // namespace

void write_junit(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& run_spec) {
  struct Counts {
    std::size_t tests = 0, failures = 0, skipped = 0;
  };
  auto count = [&](const FileResult& r, const Spec& spec) {
    Counts c;
    for (std::size_t i = 0; i < kRuleCount; ++i) {
      const Rule rule = static_cast<Rule>(i);
      if (is_optional_rule(rule) && !r.checked[i] && r.not_judged[i].empty()) continue;
      ++c.tests;
      if (!r.checked[i]) ++c.skipped;
      else if (r.violations.count(rule)) ++c.failures;
    }
    if (!r.doubts.empty()) ++c.tests, ++c.failures;  // the evidence testcase
    if (!r.state_source.empty())
      for (int s = 0; s <= 12; ++s) {
        if (!state_listed(r, spec, s)) continue;
        for (Rule rule : kStateRules) {
          if (!r.checked[static_cast<std::size_t>(rule)]) continue;
          ++c.tests;
          if (r.violations.count_in_state(s, rule)) ++c.failures;
        }
      }
    return c;
  };
  Counts all;
  std::size_t errors = 0;
  double seconds = 0;
  for (auto& o : outcomes) {
    seconds += o.seconds;
    if (!o.result) {
      ++all.tests;
      ++errors;
      continue;
    }
    Counts c = count(*o.result, o.spec_or(run_spec));
    all.tests += c.tests;
    all.failures += c.failures;
  }
  auto stamp = [](const FileOutcome& o) { return o.started.empty() ? std::string() : fmt::format(" timestamp=\"{}\"", o.started); };
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format("<testsuites name=\"servoscope\" tests=\"{}\" failures=\"{}\" errors=\"{}\" time=\"{}\">\n", all.tests,
                     all.failures, errors, junit_time(seconds));
  for (auto& o : outcomes) {
    if (!o.result) {
      out << fmt::format("  <testsuite name=\"{}\" tests=\"1\" failures=\"0\" errors=\"1\" skipped=\"0\" time=\"{}\"{}>\n",
                         xml_escape(o.file), junit_time(o.seconds), stamp(o));
      out << fmt::format("    <testcase classname=\"{}\" name=\"read\" file=\"{}\" time=\"{}\">\n", xml_escape(o.file),
                         xml_escape(o.file), junit_time(o.seconds));
      out << fmt::format("      <error type=\"input\" message=\"{}\"/>\n", xml_escape(o.error));
      out << "    </testcase>\n  </testsuite>\n";
      continue;
    }
    const FileResult& r = *o.result;
    const Spec& spec = o.spec_or(run_spec);
    const Counts c = count(r, spec);
    out << fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"{}\" time=\"{}\"{}>\n",
                       xml_escape(suite_name(r)), c.tests, c.failures, c.skipped, junit_time(o.seconds), stamp(o));
    const double each = c.tests ? o.seconds / static_cast<double>(c.tests) : 0;
    out << fmt::format("    <properties><property name=\"spec\" value=\"{}\"/><property name=\"signal\" value=\"{}\"/>"
                       "<property name=\"pulses\" value=\"{}\"/></properties>\n",
                       xml_escape(spec.path), xml_escape(r.signal), r.pulses());
    for (std::size_t i = 0; i < kRuleCount; ++i) {
      const Rule rule = static_cast<Rule>(i);
      if (is_optional_rule(rule) && !r.checked[i] && r.not_judged[i].empty()) continue;
      testcase(out, r, std::string(rule_name(rule)), each, r.checked[i], r.violations.count(rule),
               [rule](const Violation& v) { return v.rule == rule; }, rule_name(rule), r.not_judged[i]);
    }
    if (!r.doubts.empty()) {
      // the figures behind the verdict are not sound: no pass without saying so
      std::string body;
      for (auto& d : r.doubts) body += fmt::format("{}: {}\n", d.figure, d.reason);
      out << fmt::format("    <testcase classname=\"{}\" name=\"evidence\" file=\"{}\" time=\"{}\">\n      <failure type=\"uncertain\" "
                         "message=\"{}: {}\">{}</failure>\n    </testcase>\n",
                         xml_escape(suite_name(r)), xml_escape(r.file), junit_time(each), xml_escape(r.doubts[0].figure), xml_escape(r.doubts[0].reason),
                         xml_escape(body));
    }
    if (!r.state_source.empty())
      for (int s = 0; s <= 12; ++s) {
        if (!state_listed(r, spec, s)) continue;
        for (Rule rule : kStateRules) {
          if (!r.checked[static_cast<std::size_t>(rule)]) continue;
          testcase(out, r, fmt::format("state {} {}: {}", s, para::state_symbol(s), rule_name(rule)), each, true,
                   r.violations.count_in_state(s, rule),
                   [rule, s](const Violation& v) { return v.rule == rule && v.state == s; }, rule_name(rule));
        }
      }
    // the figures behind the verdict, and the plots (GitLab and Jenkins'
    // attachments plugin show [[ATTACHMENT|path]] files with the suite)
    const auto& ts = r.timescale;
    auto stats = [&](const char* label, const DurationStats& d) {
      return d.count() ? fmt::format("{} {}: min {} mean {} max {} stddev {}\n", label, d.count(),
                                     format_file_duration(r, ts.seconds(d.min())), format_file_duration(r, ts.seconds_f(d.mean())),
                                     format_file_duration(r, ts.seconds(d.max())), format_file_duration(r, ts.seconds_f(d.stddev())))
                       : fmt::format("{} 0\n", label);
    };
    std::string sys = fmt::format("{}: {} signal {}, {}\nspec {} ({})\n", r.file, verdict_word(r), r.signal, r.format,
                                  spec.name.empty() ? "(unnamed)" : spec.name, spec.path);
    sys += stats("width", r.width) + stats("period", r.period);
    for (const auto& d : r.doubts) sys += fmt::format("UNCERTAIN {}: {}\n", d.figure, d.reason);
    for (const auto& a : o.attachments) sys += fmt::format("[[ATTACHMENT|{}]]\n", a);
    out << "    <system-out>" << xml_escape(sys) << "</system-out>\n";
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
}

}  // namespace servoscope

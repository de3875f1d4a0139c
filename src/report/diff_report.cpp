#include "servoscope/report/diff_report.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "servoscope/report/ci.hpp"
#include "servoscope/report/report.hpp"

namespace servoscope {
namespace {

bool is_count(const FigureChange& c) { return c.count; }

std::string figure_text(const FigureChange& c, std::optional<Femtos> v) {
  if (!v) return "-";
  if (is_count(c)) return std::to_string(*v);
  return format_duration(seconds_from_femtos(*v), 1e-9);
}

std::string shift_text(const FigureChange& c) {
  if (!c.base || !c.now) return "";
  if (is_count(c)) return fmt::format("{:+d}", *c.now - *c.base);
  const double us = seconds_from_femtos(*c.now - *c.base) * 1e6;
  return fmt::format("{:+.3f} µs", us);
}

std::string limit_text(const FigureChange& c) {
  if (!c.judged || is_count(c)) return c.note;
  const double lim = seconds_from_femtos(c.limit) * 1e6;
  return c.figure == "period jitter" || c.figure == "update jitter" ? fmt::format("≤ +{:g} µs", lim) : fmt::format("±{:g} µs", lim);
}

std::string counts_text(const SignalDiff& d, bool appeared) {
  std::string s;
  for (const auto& [rule, v] : d.violation_change)
    if (appeared ? v > 0 : v < 0) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", rule, appeared ? v : -v);
  return s;
}

// The reasons a signal regressed, each in a line.
std::vector<std::string> regressions(const SignalDiff& d) {
  std::vector<std::string> out;
  for (const auto& c : d.changes)
    if (c.regression) out.push_back(fmt::format("{} {}: {}", c.scope, c.figure, c.note));
  if (const std::string s = counts_text(d, true); !s.empty()) out.push_back("new violations: " + s);
  return out;
}

// The signal's verdict: a regression outranks a doubt.
std::string_view diff_verdict(const SignalDiff& d) {
  return d.regression ? "REGRESSION" : d.uncertain() ? "CANNOT TELL" : "no regression";
}

}  // namespace

void write_diff_text(std::ostream& out, const std::vector<SignalDiff>& diffs, bool all_figures) {
  std::size_t regressed = 0, untold = 0;
  for (const auto& d : diffs) {
    regressed += d.regression;
    untold += !d.regression && d.uncertain();
    out << fmt::format("\nsignal {}: {}\n  base {}\n  new  {}\n", d.signal, diff_verdict(d), d.base_file, d.new_file);
    out << fmt::format("  {:<22} {:<15} {:>14} {:>14} {:>13}  {}\n", "", "figure", "base", "new", "shift", "limit");
    for (const auto& c : d.changes) {
      // states whose figures stayed inside their limits are one line each unless --all
      if (!all_figures && c.scope != "signal" && !c.regression && c.figure != "mean width" && c.figure != "lowest goal" &&
          c.figure != "highest goal")
        continue;
      out << fmt::format("  {:<22} {:<15} {:>14} {:>14} {:>13}  {}{}\n", c.scope, c.figure, figure_text(c, c.base),
                         figure_text(c, c.now), shift_text(c), limit_text(c), c.regression ? "  REGRESSION" : "");
    }
    if (const std::string s = counts_text(d, true); !s.empty()) out << "  new violations: " << s << "\n";
    if (const std::string s = counts_text(d, false); !s.empty()) out << "  vanished violations: " << s << "\n";
    for (const auto& why : d.cannot_tell) out << "  cannot tell: " << why << "\n";
  }
  out << fmt::format("\n{} signal{} compared: {} regressed", diffs.size(), diffs.size() == 1 ? "" : "s", regressed);
  if (untold) out << fmt::format(", {} cannot tell", untold);
  out << "\n";
  for (const auto& d : diffs)
    for (const auto& why : regressions(d)) out << fmt::format("REGRESSION: {}: {}\n", d.signal, why);
  for (const auto& d : diffs)
    for (const auto& why : d.cannot_tell) out << fmt::format("CANNOT TELL: {}: {}\n", d.signal, why);
}

std::string json_diff(const std::vector<SignalDiff>& diffs) {
  using nlohmann::json;
  json all = json::array();
  bool any = false, untold = false;
  for (const auto& d : diffs) {
    any = any || d.regression;
    untold = untold || d.uncertain();
    json changes = json::array();
    for (const auto& c : d.changes) {
      auto v = [&](std::optional<Femtos> x) {
        return !x ? json(nullptr) : is_count(c) ? json(*x) : json(seconds_from_femtos(*x));
      };
      json j{{"scope", c.scope}, {"figure", c.figure}, {"judged", c.judged}, {"regression", c.regression}};
      j[is_count(c) ? "base" : "base_s"] = v(c.base);
      j[is_count(c) ? "new" : "new_s"] = v(c.now);
      if (!is_count(c)) {
        j["shift_s"] = c.base && c.now ? json(seconds_from_femtos(*c.now - *c.base)) : json(nullptr);
        j["limit_s"] = c.judged ? json(seconds_from_femtos(c.limit)) : json(nullptr);
      }
      if (!c.note.empty()) j["note"] = c.note;
      changes.push_back(j);
    }
    json appeared = json::object(), vanished = json::object();
    for (const auto& [rule, n] : d.violation_change) {
      if (n > 0) appeared[rule] = n;
      if (n < 0) vanished[rule] = -n;
    }
    all.push_back({{"signal", d.signal}, {"base", d.base_file}, {"new", d.new_file}, {"regression", d.regression},
                   {"changes", changes}, {"new_violations", appeared}, {"vanished_violations", vanished},
                   {"regressions", regressions(d)}, {"uncertain", d.uncertain()}, {"cannot_tell", d.cannot_tell}});
  }
  return json{{"regression", any}, {"uncertain", untold}, {"signals", all}}.dump(2, ' ', false,
                                                                               nlohmann::json::error_handler_t::replace);
}

void write_diff_junit(std::ostream& out, const std::vector<SignalDiff>& diffs) {
  std::size_t tests = 0, failures = 0;
  for (const auto& d : diffs)
    for (const auto& c : d.changes) tests += c.judged, failures += c.regression;
  for (const auto& d : diffs) tests += 2, failures += !counts_text(d, true).empty() + d.uncertain();
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format("<testsuites name=\"servoscope diff\" tests=\"{}\" failures=\"{}\" errors=\"0\">\n", tests, failures);
  for (const auto& d : diffs) {
    const std::string suite = xml_escape(d.new_file + ":" + d.signal);
    std::size_t t = 2, f = !counts_text(d, true).empty() + d.uncertain();
    for (const auto& c : d.changes) t += c.judged, f += c.regression;
    out << fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"0\">\n", suite, t, f);
    for (const auto& c : d.changes) {
      if (!c.judged) continue;
      out << fmt::format("    <testcase classname=\"{}\" name=\"{}\"", suite, xml_escape(c.scope + ": " + c.figure));
      if (!c.regression) {
        out << "/>\n";
        continue;
      }
      out << fmt::format(">\n      <failure type=\"regression\" message=\"{}\">base {}, new {}, shift {}, limit {}</failure>\n    </testcase>\n",
                         xml_escape(c.note), xml_escape(figure_text(c, c.base)), xml_escape(figure_text(c, c.now)),
                         xml_escape(shift_text(c)), xml_escape(limit_text(c)));
    }
    const std::string appeared = counts_text(d, true);
    out << fmt::format("    <testcase classname=\"{}\" name=\"violations\"", suite);
    if (appeared.empty()) out << "/>\n";
    else out << fmt::format(">\n      <failure type=\"regression\" message=\"new violations: {}\"/>\n    </testcase>\n", xml_escape(appeared));
    // the evidence itself: a diff of runs without pulses, or in doubt, is no pass
    out << fmt::format("    <testcase classname=\"{}\" name=\"evidence\"", suite);
    if (!d.uncertain()) {
      out << "/>\n";
    } else {
      std::string all;
      for (const auto& why : d.cannot_tell) all += (all.empty() ? "" : "; ") + why;
      out << fmt::format(">\n      <failure type=\"uncertain\" message=\"cannot tell: {}\"/>\n    </testcase>\n", xml_escape(all));
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
}

void write_diff_annotations(std::ostream& out, const std::vector<SignalDiff>& diffs, const std::string& workspace) {
  std::size_t shown = 0, total = 0;
  for (const auto& d : diffs) total += regressions(d).size();
  for (const auto& d : diffs)
    for (const auto& why : regressions(d))
      if (shown < 9) {
        out << github_command("error", {d.new_file, 0, 0}, fmt::format("servoscope diff: {}", d.signal), why, workspace);
        ++shown;
      }
  std::size_t untold = 0;
  for (const auto& d : diffs)
    for (const auto& why : d.cannot_tell)
      if (shown < 9) {
        out << github_command("warning", {d.new_file, 0, 0}, fmt::format("servoscope diff: {} cannot tell", d.signal), why, workspace);
        ++shown, ++untold;
      }
  if (total) out << github_command("error", {}, "servoscope diff: REGRESSION", fmt::format("{} regression{} ({} shown)", total, total == 1 ? "" : "s", shown - untold), workspace);
  else if (untold) out << github_command("warning", {}, "servoscope diff: CANNOT TELL", fmt::format("{} signal{} compared on evidence that cannot show the timing unchanged", diffs.size(), diffs.size() == 1 ? "" : "s"), workspace);
  else out << github_command("notice", {}, "servoscope diff: no regression", fmt::format("{} signal{} compared", diffs.size(), diffs.size() == 1 ? "" : "s"), workspace);
}

}  // namespace servoscope

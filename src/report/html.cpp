#include "servoscope/report/report_html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <set>
#include <sstream>

#include "servoscope/para/para.hpp"
#include "servoscope/report/serial_report.hpp"

namespace servoscope {

namespace {

std::string esc(std::string_view s) { return xml_escape(s); }

void replace_all(std::string& s, std::string_view from, std::string_view to) {
  for (std::size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size()) s.replace(p, from.size(), to);
}

// The <svg> element of a gnuplot SVG file, its ids made unique to the page.
std::string inline_svg(std::string svg, int n) {
  const auto start = svg.find("<svg");
  if (start == std::string::npos) return "<p>(figure missing)</p>";
  svg.erase(0, start);
  const std::string p = fmt::format("f{}-", n);
  replace_all(svg, "id='", "id='" + p);
  replace_all(svg, "id=\"", "id=\"" + p);
  replace_all(svg, "url(#", "url(#" + p);
  replace_all(svg, "href='#", "href='#" + p);
  replace_all(svg, "href=\"#", "href=\"#" + p);
  return svg;
}

std::string dur(const FileResult& r, double s) { return format_file_duration(r, s); }

std::string stats_row(const FileResult& r, const char* label, const DurationStats& d) {
  if (d.count() == 0) return fmt::format("<tr><th>{}</th><td>0</td><td></td><td></td><td></td><td></td></tr>\n", label);
  const auto& ts = r.timescale;
  return fmt::format("<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", label, d.count(),
                     esc(dur(r, ts.seconds(d.min()))), esc(dur(r, ts.seconds_f(d.mean()))), esc(dur(r, ts.seconds(d.max()))),
                     esc(dur(r, ts.seconds_f(d.stddev()))));
}

constexpr const char* kStyle = R"(
body { font-family: "DejaVu Sans", system-ui, sans-serif; margin: 2em auto; max-width: 1180px; color: #222; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; margin-top: 2em; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; }
.verdict { font-size: 1.3em; padding: 0.6em 1em; border-radius: 6px; margin: 1em 0; }
.pass { background: #e3f4e3; color: #1d5e1d; }
.fail { background: #fbe3e3; color: #8a1c1c; }
.badge { font-size: 0.8em; padding: 0.1em 0.5em; border-radius: 4px; margin-left: 0.5em; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.92em; }
th, td { border: 1px solid #ddd; padding: 0.25em 0.6em; text-align: right; white-space: nowrap; }
td.l { white-space: normal; }
th { background: #f4f4f4; }
td.l, th.l { text-align: left; }
pre { background: #f8f8f8; padding: 0.8em; overflow-x: auto; }
figure { margin: 1.2em 0; }
figure svg { max-width: 100%; height: auto; }
figcaption { font-size: 0.9em; color: #555; }
details { margin-top: 1.2em; }
details > summary { cursor: pointer; list-style-position: outside; }
details > summary h2 { display: inline; border: none; }
.uncertain { background: #fff2c2; color: #6b5200; }
)";

}  // namespace

void write_html_report(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& spec,
                       const std::vector<std::vector<HtmlFigure>>& figures, const std::vector<HtmlFigure>& shared,
                       std::size_t max_violations) {
  std::size_t failed = 0, errors = 0, uncertain = 0;
  std::array<std::uint64_t, kRuleCount> totals{};
  for (const auto& o : outcomes) {
    if (!o.result) {
      ++errors;
      continue;
    }
    if (o.result->verdict() == "fail") ++failed;
    if (o.result->verdict() == "uncertain") ++uncertain;
    for (std::size_t i = 0; i < kRuleCount; ++i) totals[i] += o.result->violations.count(static_cast<Rule>(i));
  }
  std::string counts;
  for (std::size_t i = 0; i < kRuleCount; ++i)
    if (totals[i]) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", rule_name(static_cast<Rule>(i)), totals[i]);
  const bool pass = failed == 0 && errors == 0 && uncertain == 0;
  // a failure outranks doubt, doubt outranks a pass
  const char* word = pass ? "PASS" : failed || errors ? "FAIL" : "UNCERTAIN";
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>servoscope report: " << word
      << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  out << "<h1>servoscope report</h1>\n";
  out << fmt::format("<div class=\"verdict {}\" id=\"verdict\">{} — {}: {} passed, {} failed{}{}{}</div>\n",
                     pass ? "pass" : "fail", word, outcomes_counted(outcomes), outcomes.size() - failed - errors - uncertain, failed,
                     uncertain ? fmt::format(", {} uncertain", uncertain) : "",
                     errors ? fmt::format(", {} unreadable", errors) : "", counts.empty() ? "" : esc(fmt::format(" ({})", counts)));
  std::ostringstream spec_text;
  write_spec_text(spec_text, spec);
  out << "<pre>" << esc(spec_text.str()) << "</pre>\n";

  // several results (a robot's servos): a table of verdicts first, then each
  // in a section of its own, open when it did not pass, folded when it did
  const bool several = outcomes.size() > 1;
  auto badge = [](const FileResult& r) {
    return fmt::format("<span class=\"badge {}\">{}</span>", r.verdict() == "pass" ? "pass" : r.verdict() == "fail" ? "fail" : "uncertain",
                       verdict_word(r));
  };
  if (several) {
    out << "<table><tr><th class=\"l\">signal</th><th class=\"l\">verdict</th><th>pulses</th><th>width min … max</th>"
           "<th>period</th><th class=\"l\">violations</th></tr>\n";
    for (std::size_t f = 0; f < outcomes.size(); ++f) {
      const FileOutcome& o = outcomes[f];
      const std::string label = esc(outcome_label(outcomes, o));
      if (!o.result) {
        out << fmt::format("<tr><td class=\"l\"><a href=\"#file-{}\">{}</a></td><td class=\"l\"><span class=\"badge fail\">ERROR"
                           "</span></td><td></td><td></td><td></td><td class=\"l\">{}</td></tr>\n",
                           f, label, esc(o.error_message.empty() ? o.error : o.error_message));
        continue;
      }
      const FileResult& r = *o.result;
      const auto& ts = r.timescale;
      std::string note = rule_counts(r);
      if (r.violations.total() == 0 && !r.doubts.empty()) note = "doubt: " + r.doubts.front().figure;
      out << fmt::format("<tr><td class=\"l\"><a href=\"#file-{}\">{}</a></td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td>"
                         "<td class=\"l\">{}</td></tr>\n",
                         f, label, badge(r), r.pulses(),
                         r.width.count() ? esc(dur(r, ts.seconds(r.width.min())) + " … " + dur(r, ts.seconds(r.width.max()))) : "-",
                         r.period.count() ? esc(dur(r, ts.seconds_f(r.period.mean()))) : "-", esc(note));
    }
    out << "</table>\n";
  }

  int fig = 0;
  std::set<std::string> captioned;  // a figure's caption once a page, not once a servo
  for (std::size_t f = 0; f < outcomes.size(); ++f) {
    const FileOutcome& o = outcomes[f];
    const Spec& file_spec = o.spec_or(spec);
    if (!o.result) {
      out << fmt::format("<h2 id=\"file-{}\">{} <span class=\"badge fail\">ERROR</span></h2>\n<pre>{}</pre>\n", f, esc(o.file),
                         esc(o.error));
      continue;
    }
    const FileResult& r = *o.result;
    const std::string title = several ? esc(outcome_label(outcomes, o)) : esc(r.file);
    if (several)
      out << fmt::format("<details id=\"file-{}\"{}><summary><h2>{} {}</h2></summary>\n", f, r.passed() ? "" : " open", title,
                         badge(r));
    else
      out << fmt::format("<h2 id=\"file-{}\">{} {}</h2>\n", f, title, badge(r));
    out << fmt::format("<p>signal <b>{}</b>, {}, {} {}, {} captured</p>\n", esc(r.signal), esc(r.format),
                       r.resolution > r.timescale.fs_per_tick ? "resolution" : "timescale",
                       esc(r.resolution > r.timescale.fs_per_tick ? format_duration(seconds_from_femtos(r.resolution), 1e-15, 0)
                                                                  : r.timescale.to_string()),
                       esc(dur(r, r.timescale.seconds(r.end - r.start))));
    out << "<table><tr><th></th><th>count</th><th>min</th><th>mean</th><th>max</th><th>stddev</th></tr>\n"
        << stats_row(r, "width", r.width) << stats_row(r, "period", r.period);
    if (r.rise_time.count()) out << stats_row(r, "rise 10–90 %", r.rise_time);
    if (r.fall_time.count()) out << stats_row(r, "fall 90–10 %", r.fall_time);
    for (auto [label, u] : {std::pair{"rise 10–90 %", &r.rise_unresolved}, std::pair{"fall 90–10 %", &r.fall_unresolved}})
      if (u->edges)
        out << fmt::format("<tr><td class=\"l\">{}</td><td colspan=\"5\" class=\"l\">{}</td></tr>\n", label,
                           esc(unresolved_text(r, *u)));
    out << "</table>\n";
    out << "<table><tr><th class=\"l\">rule</th><th class=\"l\">verdict</th><th>violations</th></tr>\n";
    for (std::size_t i = 0; i < kRuleCount; ++i) {
      const Rule rule = static_cast<Rule>(i);
      if (!r.not_judged[i].empty()) {
        out << fmt::format("<tr><td class=\"l\">{}</td><td class=\"l\">not judged: {}</td><td></td></tr>\n", rule_name(rule),
                           esc(r.not_judged[i]));
        continue;
      }
      if (!r.checked[i]) continue;
      const auto n = r.violations.count(rule);
      out << fmt::format("<tr><td class=\"l\">{}</td><td class=\"l {}\">{}</td><td>{}</td></tr>\n", rule_name(rule),
                         n ? "fail" : "pass", n ? "FAIL" : "pass", n);
    }
    out << "</table>\n";
    if (r.horn) out << "<p><b>Horn</b> — " << esc(horn_text(r)) << "</p>\n";
    if (r.displacement) out << "<p><b>Track</b> — " << esc(track_text(r)) << "</p>\n";
    if (!r.state_source.empty()) {
      const bool horn = r.horn.has_value();
      out << fmt::format("<p>states from {}</p>\n", esc(r.state_source));
      out << "<table><tr><th>state</th><th class=\"l\">name</th><th>pulses</th><th>min</th><th>mean</th><th>max</th>"
             "<th>window</th><th>violations</th><th class=\"l\">verdict</th><th>settling, not judged</th>"
          << (horn ? "<th>horn settles (model)</th>" : "") << "</tr>\n";
      for (const auto& st : file_spec.states) {
        const DurationStats& d = r.state_widths[static_cast<std::size_t>(st.id)];
        const DurationStats& settle = r.state_settling[static_cast<std::size_t>(st.id)];
        const auto n = r.violations.count_in_state(st.id);
        const auto& ts = r.timescale;
        out << fmt::format(
            "<tr><td>{} {}</td><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{} … {}</td><td>{}</td>"
            "<td class=\"l {}\">{}</td><td>{}</td>{}</tr>\n",
            st.id, esc(para::state_symbol(st.id)), esc(st.action.empty() ? std::string(para::state_name(st.id)) : st.action),
            d.count(), d.count() ? esc(dur(r, ts.seconds(d.min()))) : "", d.count() ? esc(dur(r, ts.seconds_f(d.mean()))) : "",
            d.count() ? esc(dur(r, ts.seconds(d.max()))) : "", esc(dur(r, seconds_from_femtos(st.lo()))),
            esc(dur(r, seconds_from_femtos(st.hi()))), n, n ? "fail" : d.count() ? "pass" : "",
            n ? "FAIL" : d.count() ? "pass" : settle.count() ? "not judged" : "not seen",
            settle.count() ? esc(fmt::format("{}: {} … {}", settle.count(), dur(r, ts.seconds(settle.min())), dur(r, ts.seconds(settle.max()))))
                           : std::string("-"),
            horn ? "<td>" + esc(horn_settling_text(r, st.id)) + "</td>" : std::string());
      }
      out << "</table>\n";
    }
    if (f < figures.size())
      for (const auto& fg : figures[f]) {
        const bool first = captioned.insert(fg.caption).second || fg.kind.empty();
        out << "<figure>" << inline_svg(fg.svg, ++fig) << "<figcaption>" << esc(first ? fg.caption : fg.kind) << "</figcaption></figure>\n";
      }
    if (r.violations.total()) {
      // up to max_violations of each rule, so that a flood of one hides no other; in time order
      std::vector<const Violation*> rows;
      std::array<std::size_t, kRuleCount> taken{};
      for (const auto& v : r.violations.kept())
        if (taken[static_cast<std::size_t>(v.rule)]++ < max_violations) rows.push_back(&v);
      std::stable_sort(rows.begin(), rows.end(), [](const Violation* a, const Violation* b) { return a->at < b->at; });
      const bool all = rows.size() == r.violations.total();
      out << fmt::format("<h3>Violations ({} in all{})</h3>\n", r.violations.total(),
                         all ? "" : fmt::format("; the first {} of each rule listed", max_violations));
      out << "<table><tr><th class=\"l\">rule</th><th>time</th><th>source line</th><th class=\"l\">what</th></tr>\n";
      for (const Violation* v : rows) {
        const std::string line = violation_line(r, *v);
        const auto what = line.find("violation: ");
        out << fmt::format("<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td class=\"l\">{}</td></tr>\n", rule_name(v->rule),
                           esc(format_instant(v->at, r.timescale, r.timescale.tick_seconds())), v->line,
                           esc(what == std::string::npos ? line : line.substr(what + 11)));
      }
      out << "</table>\n";
    }
    if (several) out << "</details>\n";
  }
  for (const auto& fg : shared)
    out << "<figure>" << inline_svg(fg.svg, ++fig) << "<figcaption>" << esc(fg.caption) << "</figcaption></figure>\n";
  out << "<p style=\"color:#888;font-size:0.8em\">written by servoscope 0.1.0</p>\n</body>\n</html>\n";
}

void write_serial_html(std::ostream& out, const std::vector<SerialResult>& results, const Spec& spec,
                       const std::vector<std::string>& svgs) {
  std::size_t failed = 0, uncertain = 0;
  for (const auto& r : results) {
    if (r.verdict() == "fail") ++failed;
    if (r.verdict() == "uncertain") ++uncertain;
  }
  const bool pass = failed == 0 && uncertain == 0;
  const char* word = pass ? "PASS" : failed ? "FAIL" : "UNCERTAIN";
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>servoscope report: " << word
      << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>servoscope report: a Dynamixel bus</h1>\n";
  out << fmt::format("<div class=\"verdict {}\" id=\"verdict\">{} — {} capture{}: {} passed, {} failed{}</div>\n",
                     pass ? "pass" : "fail", word, results.size(), results.size() == 1 ? "" : "s",
                     results.size() - failed - uncertain, failed, uncertain ? fmt::format(", {} uncertain", uncertain) : "");
  std::ostringstream spec_text;
  write_spec_text(spec_text, spec);
  out << "<pre>" << esc(spec_text.str()) << "</pre>\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    const std::string v = r.verdict() == "pass" ? "PASS" : r.verdict() == "fail" ? "FAIL" : "UNCERTAIN";
    out << fmt::format("<h2>{} <span class=\"badge {}\">{}</span></h2>\n", esc(r.capture.file),
                       r.verdict() == "pass" ? "pass" : "fail", v);
    std::ostringstream text;
    write_serial_text(text, r, spec, 100);
    out << "<pre>" << esc(text.str()) << "</pre>\n";
    if (i < svgs.size() && !svgs[i].empty())
      out << "<figure>" << inline_svg(svgs[i], static_cast<int>(i) + 1)
          << "<figcaption>Goal positions in degrees against time: each state's commanded angle, the angle limits (green) "
             "and end zones (yellow), the violations marked.</figcaption></figure>\n";
  }
  out << "<p style=\"color:#888;font-size:0.8em\">written by servoscope 0.1.0</p>\n</body>\n</html>\n";
}

}  // namespace servoscope

#include "servoscope/report/serial_report.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>

#include "servoscope/para/para.hpp"
#include "servoscope/report/ci.hpp"
#include "servoscope/report/report.hpp"
#include "horn_json.hpp"
#include "json_dump.hpp"
#include "track_json.hpp"

namespace servoscope {

namespace {

using nlohmann::json;

double res_of(const SerialCapture& c) { return c.shown_resolution(); }
std::string at_text(const SerialCapture& c, Tick t) { return format_instant(t, c.timescale, res_of(c)); }

// What a packet says, in words: the instruction and its registers, or the
// status's errors; positions also in degrees, by the AX-12A's map (decode
// has no spec to give another).
std::string meaning(const dxl::Packet& p) {
  const dxl::PositionMap map;
  using namespace dxl;
  auto regs = [&](std::uint8_t addr, std::size_t from, std::size_t n) {
    std::string out;
    for (std::size_t i = 0; i < n;) {
      const auto a = static_cast<std::uint8_t>(addr + i);
      const int size = register_size(a);
      const auto rn = register_name(a);
      if (!rn.empty() && i + size <= n) {
        const int v = size == 2 ? p.params[from + i] | (p.params[from + i + 1] << 8) : p.params[from + i];
        out += fmt::format(" {} = {}", rn, v);
        if (a == goal_position || a == present_position || a == cw_limit || a == ccw_limit)
          out += fmt::format(" ({:.1f}°)", map.degrees(v));
        if (a == return_delay) out += fmt::format(" ({} µs)", v * 2);
        i += static_cast<std::size_t>(size);
      } else {
        out += fmt::format(" [{}] = {}", a, p.params[from + i]);
        ++i;
      }
    }
    return out;
  };
  if (p.status) {
    // (appended, not "literal" + string: GCC 12 at -O3 warns of a -Wrestrict overlap it imagines)
    std::string s = p.code ? fmt::format("status, error: {}", error_names(p.code)) : std::string("status, no error");
    if (!p.params.empty() && p.read_address >= 0 && p.ok()) {
      s += ':';
      s += regs(static_cast<std::uint8_t>(p.read_address), 0, p.params.size());
    } else if (!p.params.empty()) {
      s += ", data";
      for (auto b : p.params) s += fmt::format(" {:02X}", b);
    }
    return s;
  }
  const auto name = instruction_name(p.code);
  std::string s = name.empty() ? fmt::format("instruction 0x{:02X}", p.code) : std::string(name);
  if (!p.ok()) return s;
  switch (p.code) {
    case write: case reg_write: s += regs(p.params[0], 1, p.params.size() - 1); break;
    case read: {
      const auto rn = register_name(p.params[0]);
      s += fmt::format(" {} bytes from {}", p.params[1], rn.empty() ? fmt::format("address {}", p.params[0]) : std::string(rn));
      break;
    }
    case sync_write: {
      const std::size_t len = p.params[1];
      for (std::size_t at = 2; at + len + 1 <= p.params.size(); at += len + 1)
        s += fmt::format(" | ID {}:", p.params[at]) + regs(p.params[0], at + 1, len);
      break;
    }
    default: break;
  }
  return s;
}

json rule_counts(const SerialResult& r) {
  json o = json::object();
  for (std::size_t i = 0; i < kSerialRuleCount; ++i)
    if (r.checked[i]) o[std::string(serial_rule_name(static_cast<SerialRule>(i)))] = r.counts[i];
  return o;
}

json stats(const SerialCapture& c, const DurationStats& d) {
  if (d.count() == 0) return json{{"count", 0}, {"min", nullptr}, {"mean", nullptr}, {"max", nullptr}, {"stddev", nullptr}};
  return json{{"count", d.count()}, {"min", c.timescale.seconds(d.min())}, {"mean", c.timescale.seconds_f(d.mean())},
              {"max", c.timescale.seconds(d.max())}, {"stddev", c.timescale.seconds_f(d.stddev())}};
}

std::string verdict_word(const SerialResult& r) {
  return r.verdict() == "pass" ? "PASS" : r.verdict() == "fail" ? "FAIL" : "UNCERTAIN";
}

std::string baud_text(double b) { return fmt::format("{:.0f} bd", b); }

}  // namespace

std::string packet_line(const SerialCapture& c, const dxl::Packet& p, int state) {
  std::string s = fmt::format("{}:{}: {}  {} ID {:<3} {}", c.file, p.line, at_text(c, p.start), p.status ? "<-" : "->",
                              p.id == dxl::kBroadcast ? std::string("all") : std::to_string(p.id), meaning(p));
  if (!p.ok()) s += fmt::format("  ERROR {}: {}", dxl::problem_name(p.problem), p.why);
  if (state >= 0) s += fmt::format("  [{}]", state_label(state));
  return s;
}

std::string packet_json(const SerialCapture& c, const dxl::Packet& p, int state) {
  json o{{"time_s", c.timescale.seconds(p.start)}, {"end_s", c.timescale.seconds(p.end)}, {"line", p.line},
         {"direction", p.status ? "status" : "instruction"}, {"id", p.id}, {"length", p.length}, {"bytes", p.bytes},
         {"checksum", p.checksum}, {"ok", p.ok()}};
  if (p.status) {
    o["error"] = p.code;
    o["errors"] = dxl::error_names(p.code);
  } else {
    o["instruction"] = p.code;
    o["name"] = dxl::instruction_name(p.code);
  }
  o["params"] = p.params;
  o["meaning"] = meaning(p);
  if (!p.ok()) {
    o["problem"] = dxl::problem_name(p.problem);
    o["why"] = p.why;
    o["expected_checksum"] = p.expected;
  }
  if (state >= 0) o["state"] = state;
  return o.dump(-1, ' ', false, kInvalidUtf8);
}

namespace {
// The summary after the capture's name: the check's report opens with the name itself.
std::string summary_body(const SerialCapture& c) {
  std::string s = fmt::format("{} ({}), {}: {} bytes, {} packets", c.signal, c.format,
                              c.register_trace ? "bytes written to the USART data register" : "a UART line, 8N1",
                              c.bytes, c.packets);
  if (c.register_trace) {
    s += fmt::format("\n  wire times rebuilt at {} (the trace holds the writes, not the line)", baud_text(c.baud));
  } else {
    s += fmt::format("\n  sampled at {}{}", baud_text(c.baud), c.baud_measured ? " (measured from the shortest bit)" : "");
    if (c.timing.bytes) s += fmt::format("; the edges give {}", baud_text(c.measured_baud()));
    s += fmt::format("\n  framing errors {}, glitches {}", c.framing_errors, c.glitches);
  }
  s += fmt::format(", bytes outside any packet {}", c.strays);
  if (c.bytes == 0) s += "\n  no byte decoded: is this the data line, and the baud right?";
  for (const auto& d : c.doubts) s += "\n  UNCERTAIN: " + d;
  return s;
}

json summary_object(const SerialCapture& c) {
  json o{{"file", c.file}, {"format", c.format}, {"signal", c.signal}, {"register_trace", c.register_trace},
         {"baud", c.baud}, {"baud_measured", c.baud_measured}, {"bytes", c.bytes}, {"packets", c.packets},
         {"framing_errors", c.framing_errors}, {"glitches", c.glitches}, {"strays", c.strays}};
  o["edges_baud"] = c.timing.bytes ? json(c.measured_baud()) : json(nullptr);
  o["doubts"] = c.doubts;
  json warnings = json::array();  // what the reader said of the file (rows skipped, a line low at the end…)
  for (const auto& w : c.warnings.list()) warnings.push_back({{"line", w.at.line}, {"message", w.message}});
  o["warnings"] = warnings;
  return o;
}
}  // namespace

std::string decode_summary(const SerialCapture& c) { return c.file + ": " + summary_body(c); }

std::string decode_summary_json(const SerialCapture& c) { return summary_object(c).dump(-1, ' ', false, kInvalidUtf8); }

std::string serial_violation_line(const SerialResult& r, const SerialViolation& v) {
  const auto& c = r.capture;
  std::string figures;
  if (v.measured_ticks >= 0) {
    figures = fmt::format(" {} {} {}", format_duration(c.timescale.seconds(v.measured_ticks), res_of(c)), v.relation,
                          format_duration(seconds_from_femtos(v.limit_fs), res_of(c)));
  } else if (v.rule == SerialRule::baud) {
    figures = fmt::format(" {} {} {}", baud_text(v.measured), v.relation, baud_text(v.limit));
  } else if (v.measured != 0 || v.limit != 0) {
    figures = fmt::format(" {:g} {} {:g}", v.measured, v.relation, v.limit);
  }
  std::string s = fmt::format("{}:{}: violation: {}{} at {}", c.file, v.line, serial_rule_name(v.rule), figures, at_text(c, v.at));
  if (v.state >= 0) s += fmt::format(" ({})", state_label(v.state));
  if (!v.detail.empty()) s += ": " + v.detail;
  return s;
}

void write_serial_text(std::ostream& out, const SerialResult& r, const Spec& spec, std::size_t max_lines) {
  const auto& c = r.capture;
  const auto& d = *spec.dynamixel;
  out << fmt::format("{}: {}  Dynamixel ID {} on {} ({}): {} goal writes, {} instructions, {} status packets{}\n",
                     c.file, verdict_word(r), d.id, c.signal, c.format, r.goals, r.instructions, r.statuses,
                     r.presents ? fmt::format(", {} present positions reported", r.presents) : "");
  out << "  " << summary_body(c) << "\n";
  if (r.goals)
    out << fmt::format("  goal positions {}..{} units ({:.1f}..{:.1f}°), limits {}..{}\n", r.min_goal, r.max_goal,
                       d.positions.degrees(r.min_goal), d.positions.degrees(r.max_goal), d.cw_limit, d.ccw_limit);
  const double res = res_of(c);
  if (r.update.count())
    out << fmt::format("  update period {} mean ({}..{}), {} intervals\n", format_duration(c.timescale.seconds_f(r.update.mean()), res),
                       format_duration(c.timescale.seconds(r.update.min()), res),
                       format_duration(c.timescale.seconds(r.update.max()), res), r.update.count());
  if (r.response.count())
    out << fmt::format("  status delay {} mean ({}..{}), spec {} ± {}\n", format_duration(c.timescale.seconds_f(r.response.mean()), res),
                       format_duration(c.timescale.seconds(r.response.min()), res),
                       format_duration(c.timescale.seconds(r.response.max()), res),
                       format_duration(seconds_from_femtos(d.return_delay), res),
                       format_duration(seconds_from_femtos(d.return_tolerance), res));
  if (r.horn) out << "  horn: " << horn_text(*r.horn, c.timescale, res) << "\n";
  for (int s = 1; s <= 12; ++s) {
    const auto& f = r.states[static_cast<std::size_t>(s)];
    const StateSpec* ss = spec.state(s);
    if (!ss || (f.goals == 0 && f.settling == 0)) continue;
    out << fmt::format("  {:<10} goal {}..{} (spec {}): {} judged, {} settling, {} violation{}{}\n", state_label(s),
                       f.min, f.max, ss->position, f.goals, f.settling, f.violations, f.violations == 1 ? "" : "s",
                       r.horn ? "; horn settles (model) " + horn_settling_text(r.horn_settling, r.horn_unsettled, s, c.timescale, res)
                              : "");
  }
  for (std::size_t i = 0; i < kSerialRuleCount; ++i) {
    const auto rule = static_cast<SerialRule>(i);
    if (r.checked[i]) {
      out << fmt::format("  {:<15} {}\n", serial_rule_name(rule), r.counts[i] ? fmt::format("FAIL {}", r.counts[i]) : "pass");
    } else if (!r.not_judged[i].empty()) {
      out << fmt::format("  {:<15} NOT JUDGED: {}\n", serial_rule_name(rule), r.not_judged[i]);
    }
  }
  if (r.track) {
    // the robot's track, apart from the bus's rules (whose collision is two drivers at once)
    const FileResult& t = *r.track;
    for (Rule rule : {Rule::collision, Rule::clearance, Rule::progress}) {
      const auto i = static_cast<std::size_t>(rule);
      if (t.checked[i]) {
        const auto n = t.violations.count(rule);
        out << fmt::format("  track {:<9} {}\n", rule_name(rule), n ? fmt::format("FAIL {}", n) : "pass");
      } else if (!t.not_judged[i].empty()) {
        out << fmt::format("  track {:<9} NOT JUDGED: {}\n", rule_name(rule), t.not_judged[i]);
      }
    }
    out << "  track: " << track_text(t) << "\n";
  }
  for (std::size_t i = c.doubts.size(); i < r.doubts.size(); ++i) out << "  UNCERTAIN: " << r.doubts[i] << "\n";
  // the reader's warnings, as a PWM check prints them (a bus check had kept them to itself)
  for (const auto& w : c.warnings.list()) out << w.to_string() << "\n";
  if (c.warnings.dropped()) out << fmt::format("{}: … {} more warnings\n", c.file, c.warnings.dropped());
  std::array<std::size_t, kSerialRuleCount> shown{};
  for (const auto& v : r.kept) {
    auto& n = shown[static_cast<std::size_t>(v.rule)];
    if (max_lines && n++ >= max_lines) continue;
    out << serial_violation_line(r, v) << "\n";
  }
  for (std::size_t i = 0; i < kSerialRuleCount; ++i)
    if (max_lines && r.counts[i] > max_lines)
      out << fmt::format("  … and {} more {} violations\n", r.counts[i] - max_lines, serial_rule_name(static_cast<SerialRule>(i)));
  if (r.track)
    for (const Violation& v : r.track->violations.kept()) out << violation_line(*r.track, v) << "\n";
}

std::string serial_json(const SerialResult& r, const Spec& spec) {
  const auto& c = r.capture;
  json o = summary_object(c);
  o["protocol"] = "dynamixel";
  o["id"] = spec.dynamixel->id;
  o["spec"] = spec.path;
  o["verdict"] = r.verdict();
  o["uncertain"] = r.verdict() == "uncertain";
  o["start_s"] = c.timescale.seconds(c.start);
  o["end_s"] = c.timescale.seconds(c.end);
  o["goals"] = r.goals;
  o["instructions"] = r.instructions;
  o["statuses"] = r.statuses;
  o["presents"] = r.presents;
  o["other_ids"] = r.other_ids;
  o["goal_min"] = r.goals ? json(r.min_goal) : json(nullptr);
  o["goal_max"] = r.goals ? json(r.max_goal) : json(nullptr);
  // the goals in order, [position, writes] a run, while they fit (a diff compares them)
  if (!r.goal_runs_cut) {
    json seq = json::array();
    for (const auto& g : r.goal_runs) seq.push_back({g.position, g.writes});
    o["goal_sequence"] = seq;
  }
  o["update_s"] = stats(c, r.update);
  o["status_delay_s"] = stats(c, r.response);
  json rules = json::array();
  for (std::size_t i = 0; i < kSerialRuleCount; ++i)
    if (r.checked[i]) rules.push_back(serial_rule_name(static_cast<SerialRule>(i)));
  o["rules"] = rules;
  json nj = json::object();
  for (std::size_t i = 0; i < kSerialRuleCount; ++i)
    if (!r.not_judged[i].empty()) nj[std::string(serial_rule_name(static_cast<SerialRule>(i)))] = r.not_judged[i];
  o["not_judged"] = nj;
  o["violation_counts"] = rule_counts(r);
  o["violation_count"] = r.total();
  json vs = json::array();
  for (const auto& v : r.kept) {
    json j{{"rule", serial_rule_name(v.rule)}, {"at_s", c.timescale.seconds(v.at)}, {"line", v.line},
           {"relation", std::string(1, v.relation)}, {"detail", v.detail}};
    j["state"] = v.state >= 0 ? json(v.state) : json(nullptr);
    if (v.measured_ticks >= 0) {
      j["measured_s"] = c.timescale.seconds(v.measured_ticks);
      j["limit_s"] = seconds_from_femtos(v.limit_fs);
    } else {
      j["measured"] = v.measured;
      j["limit"] = v.limit;
    }
    vs.push_back(j);
  }
  o["violations"] = vs;
  json st = json::array();
  for (int s = 1; s <= 12; ++s) {
    const auto& f = r.states[static_cast<std::size_t>(s)];
    if (const StateSpec* ss = spec.state(s))
      st.push_back(json{{"id", s}, {"position", ss->position}, {"goals", f.goals}, {"settling", f.settling},
                        {"min", f.goals ? json(f.min) : json(nullptr)}, {"max", f.goals ? json(f.max) : json(nullptr)},
                        {"violations", f.violations}});
  }
  o["states"] = st;
  if (r.horn) {
    const Timescale& ts = c.timescale;
    o["horn"] = horn_json(*r.horn, ts, "the goal positions");
    json settle = json::array();
    for (int s = 1; s <= 12; ++s) {
      const DurationStats& d = r.horn_settling[static_cast<std::size_t>(s)];
      if (d.count() == 0 && r.horn_unsettled[static_cast<std::size_t>(s)] == 0) continue;
      settle.push_back({{"id", s}, {"settled", d.count()}, {"overtaken", r.horn_unsettled[static_cast<std::size_t>(s)]},
                        {"max_s", d.count() ? json(ts.seconds(d.max())) : json(nullptr)},
                        {"mean_s", d.count() ? json(ts.seconds_f(d.mean())) : json(nullptr)}});
    }
    o["horn"]["settling"] = settle;
  }
  if (r.track) o["track"] = track_rules_json(*r.track);
  o["state_source"] = r.state_source;
  o["doubts"] = r.doubts;
  return o.dump(2, ' ', false, kInvalidUtf8);
}

JunitCounts write_serial_junit_suite(std::ostream& out, const SerialResult& r, const Spec& spec, double seconds) {
  const auto& c = r.capture;
  JunitCounts n;
  for (std::size_t i = 0; i < kSerialRuleCount; ++i) {
    if (r.checked[i]) ++n.tests, n.failures += r.counts[i] > 0;
    else if (!r.not_judged[i].empty()) ++n.tests, ++n.skipped;
  }
  if (!r.doubts.empty()) ++n.tests, ++n.failures;
  if (r.track)
    for (Rule rule : {Rule::collision, Rule::clearance, Rule::progress}) {
      const auto i = static_cast<std::size_t>(rule);
      if (r.track->checked[i]) ++n.tests, n.failures += r.track->violations.count(rule) > 0;
      else if (!r.track->not_judged[i].empty()) ++n.tests, ++n.skipped;
    }
  const std::string suite = xml_escape(fmt::format("{} (Dynamixel ID {})", c.file, spec.dynamixel->id));
  out << fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" skipped=\"{}\" time=\"{:.3f}\">\n", suite, n.tests,
                     n.failures, n.skipped, seconds);
  for (std::size_t i = 0; i < kSerialRuleCount; ++i) {
    const auto name = serial_rule_name(static_cast<SerialRule>(i));
    if (!r.checked[i] && r.not_judged[i].empty()) continue;
    out << fmt::format("    <testcase classname=\"{}\" name=\"{}\" file=\"{}\"", suite, name, xml_escape(c.file));
    if (!r.checked[i]) {
      out << fmt::format("><skipped message=\"{}\"/></testcase>\n", xml_escape("not judged: " + r.not_judged[i]));
      continue;
    }
    if (r.counts[i] == 0) {
      out << "/>\n";
      continue;
    }
    std::string first, lines;
    for (const auto& v : r.kept)
      if (static_cast<std::size_t>(v.rule) == i) {
        if (first.empty()) first = serial_violation_line(r, v);
        lines += serial_violation_line(r, v) + "\n";
      }
    out << fmt::format("><failure type=\"{}\" message=\"{} violation{}: {}\">{}</failure></testcase>\n", name, r.counts[i],
                       r.counts[i] == 1 ? "" : "s", xml_escape(first), xml_escape(lines));
  }
  if (r.track) {
    const FileResult& t = *r.track;
    for (Rule rule : {Rule::collision, Rule::clearance, Rule::progress}) {
      const auto i = static_cast<std::size_t>(rule);
      if (!t.checked[i] && t.not_judged[i].empty()) continue;
      out << fmt::format("    <testcase classname=\"{}\" name=\"track {}\" file=\"{}\"", suite, rule_name(rule), xml_escape(c.file));
      if (!t.checked[i]) {
        out << fmt::format("><skipped message=\"{}\"/></testcase>\n", xml_escape("not judged: " + t.not_judged[i]));
        continue;
      }
      std::string first, lines;
      for (const Violation& v : t.violations.kept())
        if (v.rule == rule) {
          if (first.empty()) first = violation_line(t, v);
          lines += violation_line(t, v) + "\n";
        }
      const auto count = t.violations.count(rule);
      if (count == 0) out << "/>\n";
      else
        out << fmt::format("><failure type=\"{}\" message=\"{} violation{}: {}\">{}</failure></testcase>\n", rule_name(rule),
                           count, count == 1 ? "" : "s", xml_escape(first), xml_escape(lines));
    }
  }
  if (!r.doubts.empty()) {
    std::string all;
    for (const auto& d : r.doubts) all += d + "\n";
    out << fmt::format("    <testcase classname=\"{}\" name=\"evidence\" file=\"{}\"><failure type=\"uncertain\" "
                       "message=\"{}\">{}</failure></testcase>\n",
                       suite, xml_escape(c.file), xml_escape("UNCERTAIN: " + r.doubts.front()), xml_escape(all));
  }
  out << "  </testsuite>\n";
  return n;
}

void write_serial_junit(std::ostream& out, const std::string& suites, const JunitCounts& n) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format("<testsuites name=\"servoscope\" tests=\"{}\" failures=\"{}\" skipped=\"{}\">\n", n.tests, n.failures,
                     n.skipped);
  out << suites << "</testsuites>\n";
}

void write_serial_annotations(std::ostream& out, const SerialResult& r, std::size_t max_per_kind, std::string_view workspace) {
  const auto& c = r.capture;
  std::vector<const SerialViolation*> order;
  std::array<bool, kSerialRuleCount> first{};
  for (const auto& v : r.kept)
    if (!first[static_cast<std::size_t>(v.rule)]) {
      first[static_cast<std::size_t>(v.rule)] = true;
      order.push_back(&v);
    }
  for (const auto& v : r.kept)
    if (std::find(order.begin(), order.end(), &v) == order.end()) order.push_back(&v);
  std::size_t n = 0;
  for (const auto* v : order) {
    if (n++ >= max_per_kind) break;
    out << github_command("error", {c.file, v->line, 0}, fmt::format("servoscope: {}", serial_rule_name(v->rule)),
                          serial_violation_line(r, *v), workspace);
  }
  n = 0;
  for (const auto& d : r.doubts)
    if (n++ < max_per_kind) out << github_command("warning", {c.file, 0, 0}, "servoscope: uncertain", d, workspace);
  n = 0;
  for (std::size_t i = 0; i < kSerialRuleCount; ++i)
    if (!r.not_judged[i].empty() && n++ < max_per_kind)
      out << github_command("notice", {c.file, 0, 0}, fmt::format("servoscope: {} not judged", serial_rule_name(static_cast<SerialRule>(i))),
                            r.not_judged[i], workspace);
}

void write_serial_markdown(std::ostream& out, const SerialResult& r, const Spec& spec) {
  const auto& c = r.capture;
  out << fmt::format("### servoscope: `{}` — {} (Dynamixel ID {})\n\n", c.file, verdict_word(r), spec.dynamixel->id);
  out << fmt::format("{} goal writes, {} instructions, {} status packets on {}\n\n", r.goals, r.instructions, r.statuses, c.signal);
  out << "| rule | result |\n|---|---|\n";
  for (std::size_t i = 0; i < kSerialRuleCount; ++i) {
    const auto name = serial_rule_name(static_cast<SerialRule>(i));
    if (r.checked[i]) out << fmt::format("| {} | {} |\n", name, r.counts[i] ? fmt::format("**FAIL** ({})", r.counts[i]) : "pass");
    else if (!r.not_judged[i].empty()) out << fmt::format("| {} | not judged: {} |\n", name, r.not_judged[i]);
  }
  if (r.track) {
    std::string t;
    for (Rule rule : {Rule::collision, Rule::clearance, Rule::progress}) {
      const auto k = static_cast<std::size_t>(rule);
      if (r.track->checked[k])
        t += fmt::format("{}{} {}", t.empty() ? "" : ", ", rule_name(rule), r.track->violations.count(rule) ? "FAIL" : "pass");
    }
    out << "\n**track** (" << t << "): " << track_text(*r.track) << "\n";
  }
  for (const auto& d : r.doubts) out << "\n**UNCERTAIN**: " << d << "\n";
  out << "\n";
}

}  // namespace servoscope

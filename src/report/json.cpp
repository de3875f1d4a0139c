#include <algorithm>
#include <fmt/format.h>

#include <charconv>

#include <nlohmann/json.hpp>

#include "servoscope/base/text.hpp"
#include "servoscope/para/para.hpp"
#include "servoscope/report/report.hpp"
#include "horn_json.hpp"
#include "json_dump.hpp"
#include "track_json.hpp"

namespace servoscope {
namespace {



using nlohmann::json;

json stats_json(const FileResult& r, const DurationStats& d) {
  if (d.count() == 0) return json{{"count", 0}, {"min", nullptr}, {"mean", nullptr}, {"max", nullptr}, {"stddev", nullptr}};
  return json{{"count", d.count()},
              {"min", r.timescale.seconds(d.min())},
              {"mean", r.timescale.seconds_f(d.mean())},
              {"max", r.timescale.seconds(d.max())},
              {"stddev", r.timescale.seconds_f(d.stddev())}};
}

bool v_expected_needed(const FileResult& r) { return r.violations.count(Rule::para_state) > 0; }

json result_json(const FileResult& r, const Spec* spec) {
  const double tick = r.timescale.tick_seconds();
  json j{{"file", r.file},
         {"format", r.format},
         {"signal", r.signal},
         {"timescale_s", tick},
         // every instant exact, however long the capture: ticks × timescale_fs
         // femtoseconds (a double's seconds hold 1 ns only within 104 days)
         {"timescale_fs", r.timescale.fs_per_tick},
         {"resolution_s", seconds_from_femtos(r.resolution)},
         {"start_s", r.timescale.seconds(r.start)},
         {"end_s", r.timescale.seconds(r.end)},
         {"start_tick", r.start},
         {"end_tick", r.end},
         {"count", r.pulses()},
         {"width_s", stats_json(r, r.width)},
         {"period_s", stats_json(r, r.period)}};
  if (r.period.count() > 0 && r.period.mean() > 0) {
    j["duty"] = r.width.mean() / r.period.mean();
    j["frequency_hz"] = 1.0 / r.timescale.seconds_f(r.period.mean());
  } else {
    j["duty"] = nullptr;
    j["frequency_hz"] = nullptr;
  }
  if (r.levels)
    j["levels_v"] = {{"low", r.levels->low},
                     {"high", r.levels->high},
                     {"reference", r.levels->mid},
                     {"hysteresis", {r.levels->lower, r.levels->upper}},
                     {"from", r.levels->given ? "given" : "histogram"}};
  if (r.levels && !r.levels->given && (r.levels->late || !r.levels->bimodal)) {
    j["levels_v"]["separability"] = r.levels->separability;
    j["levels_v"]["surveyed_samples"] = r.levels->surveyed;
  }
  if (!r.doubts.empty()) {
    json u = json::array();
    for (auto& d : r.doubts) u.push_back({{"figure", d.figure}, {"reason", d.reason}, {"line", d.line ? json(d.line) : json(nullptr)}});
    j["uncertain"] = u;
    j["width_s"]["uncertain"] = true;  // every doubt bears on the widths
    j["period_s"]["uncertain"] = std::any_of(r.doubts.begin(), r.doubts.end(), [](auto& d) { return d.figure != "edges"; });
  }
  if (r.rise_time.count()) j["rise_time_s"] = stats_json(r, r.rise_time);
  if (r.fall_time.count()) j["fall_time_s"] = stats_json(r, r.fall_time);
  // transitions within one sample: a bound, not a figure
  for (auto [key, u] : {std::pair{"rise_time_unresolved", &r.rise_unresolved}, std::pair{"fall_time_unresolved", &r.fall_unresolved}})
    if (u->edges) j[key] = {{"edges", u->edges}, {"bound_s", r.timescale.seconds(u->bound)}};
  if (r.overshoot_n) j["overshoot"] = {{"max", r.overshoot_max}, {"mean", r.overshoot_sum / static_cast<double>(r.overshoot_n)}};
  json warnings = json::array();
  for (auto& w : r.warnings.list()) warnings.push_back({{"line", w.at.line}, {"message", w.message}});
  j["warnings"] = warnings;
  if (r.horn) j["horn"] = horn_json(*r.horn, r.timescale, "the pulses");
  if (r.displacement) j["track"] = track_json(r);
  if (!spec) return j;
  j["spec"] = valid_utf8(spec->path);
  j["verdict"] = std::string(r.verdict());
  json rules = json::array(), counts = json::object(), list = json::array();
  for (std::size_t i = 0; i < kRuleCount; ++i) {
    const Rule rule = static_cast<Rule>(i);
    if (r.checked[i]) rules.push_back(rule_name(rule));
    if (r.checked[i] || !is_optional_rule(rule)) counts[std::string(rule_name(rule))] = r.violations.count(rule);
  }
  for (auto& v : r.violations.kept())
    list.push_back({{"rule", rule_name(v.rule)},
                    {"at_s", r.timescale.seconds(v.at)},
                    {"at_tick", v.at},
                    {"measured", r.timescale.seconds(v.measured)},
                    {"limit", seconds_from_femtos(v.limit)},
                    {"relation", std::string(1, v.relation)},
                    {"line", v.line ? json(v.line) : json(nullptr)},
                    {"state", v.state >= 0 ? json(v.state) : json(nullptr)},
                    {"within_resolution", within_resolution(r, v)}});
  {
    // signal: a count, not a duration — the pulses found and the minimum
    std::size_t k = 0;
    for (auto& v : r.violations.kept()) {
      if (v.rule == Rule::signal) {
        list[k]["limit"] = v.limit;
        list[k]["pulses"] = v.pulses;
        list[k]["message"] = violation_line(r, v);
      }
      ++k;
    }
  }
  {
    // the horn's rules: the angles concerned, named for what they are
    std::size_t k = 0;
    for (auto& v : r.violations.kept()) {
      json& e = list[k++];
      if (v.rule == Rule::stall) {
        e["command_deg"] = v.angle;
        e["stop_deg"] = v.angle_limit;
        e["charge_c"] = r.horn && r.horn->stall_current_a > 0 ? json(r.timescale.seconds(v.measured) * r.horn->stall_current_a)
                                                              : json(nullptr);
      } else if (v.rule == Rule::reach) {
        e["command_deg"] = v.angle;
        e["nearest_deg"] = v.angle_limit;
      } else if (v.rule == Rule::buzz) {
        e["step_deg"] = v.angle;
        e["deadband_deg"] = v.angle_limit;
      } else {
        track_violation_json(v, e);
      }
      if (v.rule == Rule::stall || v.rule == Rule::reach || v.rule == Rule::buzz || (v.rule == Rule::end_dwell && r.horn))
        e["predicted"] = true;  // judged on the horn model's angle, not on a measurement
    }
  }
  if (v_expected_needed(r)) {
    std::size_t k = 0;
    for (auto& v : r.violations.kept()) {
      if (v.rule == Rule::para_state) list[k]["expected_state"] = v.expected;
      ++k;
    }
  }
  json not_judged = json::object();
  for (std::size_t i = 0; i < kRuleCount; ++i)
    if (!r.not_judged[i].empty()) not_judged[std::string(rule_name(static_cast<Rule>(i)))] = valid_utf8(r.not_judged[i]);
  if (!not_judged.empty()) j["not_judged"] = not_judged;
  j["rules"] = rules;
  j["violations"] = list;
  j["violation_counts"] = counts;
  j["violations_truncated"] = list.size() < r.violations.total();
  if (r.simulator)
    j["simulator"] = {{"signal", valid_utf8(r.simulator->signal)},
                      {"pulses", r.simulator->pulses},
                      {"register_mismatches", r.simulator->mismatches},
                      {"cause", r.simulator->cause},
                      {"judged_on", "the chip's pin " + r.register_pin + ", rebuilt from the " +
                                         (r.register_pin.rfind("PWM", 0) == 0 ? register_owner(r.register_pin) : "timer") +
                                         " registers"}};
  if (r.checked[static_cast<std::size_t>(Rule::register_mismatch)]) {
    j["register_artefacts"] = r.register_artefacts;
    j["register_pin"] = r.register_pin;
    j["register_clock_hz"] = r.clock_hz;
    j["register_clock_source"] = valid_utf8(r.clock_source);
  }
  if (r.state_source.empty()) return j;
  j["state_source"] = r.state_source;
  json states = json::array();
  for (int s = 0; s <= 12; ++s) {
    const DurationStats& d = r.state_widths[static_cast<std::size_t>(s)];
    const DurationStats& settle = r.state_settling[static_cast<std::size_t>(s)];
    const StateSpec* st = spec->state(s);
    if (d.count() == 0 && settle.count() == 0 && !st) continue;
    json e{{"id", s},
           {"name", para::state_name(s)},
           {"symbol", para::state_symbol(s)},
           {"action", st ? json(st->action) : json(nullptr)},
           {"pulses", d.count() + settle.count()},
           {"judged", d.count()},
           {"width_s", stats_json(r, d)},
           {"window_s", st ? json::array({seconds_from_femtos(st->lo()), seconds_from_femtos(st->hi())}) : json(nullptr)},
           {"violations", r.violations.count_in_state(s)},
           {"settling", {{"pulses", settle.count()}, {"width_s", stats_json(r, settle)}}},
           {"verdict", r.violations.count_in_state(s) ? "fail" : d.count() ? "pass" : settle.count() ? "not judged" : "not seen"}};
    if (r.horn) {
      const DurationStats& h = r.horn_settling[static_cast<std::size_t>(s)];
      e["horn_settling"] = {{"settled", h.count()},
                            {"overtaken", r.horn_unsettled[static_cast<std::size_t>(s)]},
                            {"time_s", stats_json(r, h)},
                            {"predicted", true}};
    }
    states.push_back(e);
  }
  j["states"] = states;
  return j;
}

}  // namespace

json horn_json(const HornFigures& h, Timescale ts, const std::string& from) {
  const double pressing = ts.seconds(h.pressing);
  return {{"model", h.model.empty() ? json(nullptr) : json(valid_utf8(h.model))},
          {"predicted", true},
          {"source", "the horn model (docs/servo-model.md) from " + from + " and the spec's [servo] table: a prediction, not a measurement"},
          {"commands", h.commands},
          {"ignored_pulses", h.ignored},
          {"travel_deg", h.travel_deg},
          {"lowest_deg", h.modelled() ? json(h.lowest_deg) : json(nullptr)},
          {"highest_deg", h.modelled() ? json(h.highest_deg) : json(nullptr)},
          {"peak_speed_deg_s", h.peak_speed_deg_s},
          {"rated_speed_deg_s", h.speed_deg_s},
          {"moving_s", ts.seconds(h.moving)},
          {"at_stop_s", ts.seconds(h.at_stop)},
          {"pressing_s", pressing},
          {"longest_press_s", ts.seconds(h.longest_press)},
          {"presses", h.presses},
          {"charge_c", h.stall_current_a > 0 ? json(pressing * h.stall_current_a) : json(nullptr)}};
}

std::string json_result(const FileResult& r, const Spec* spec) { return result_json(r, spec).dump(2, ' ', false, kInvalidUtf8); }

std::string json_results(const std::vector<FileOutcome>& outcomes, const Spec* spec) {
  json all = json::array();
  for (auto& o : outcomes) {
    if (o.result) all.push_back(result_json(*o.result, o.spec ? o.spec : spec));
    else all.push_back({{"file", o.file}, {"error", o.error}, {"verdict", "error"}});
  }
  return (all.size() == 1 ? all[0] : all).dump(2, ' ', false, kInvalidUtf8);
}

void append_seconds(std::string& out, Tick ticks, Timescale ts) {
  constexpr std::uint64_t kFsPerSecond = 1'000'000'000'000'000;
  std::uint64_t whole, frac;
  Femtos fs;
  if (ticks >= 0 && !__builtin_mul_overflow(ticks, ts.fs_per_tick, &fs)) {  // the usual case: 64-bit arithmetic
    whole = static_cast<std::uint64_t>(fs) / kFsPerSecond;
    frac = static_cast<std::uint64_t>(fs) % kFsPerSecond;
  } else {
    __int128 wide = static_cast<__int128>(ticks) * ts.fs_per_tick;
    if (wide < 0) {
      out.push_back('-');
      wide = -wide;
    }
    whole = static_cast<std::uint64_t>(wide / kFsPerSecond);
    frac = static_cast<std::uint64_t>(wide % kFsPerSecond);
  }
  char digits[40];
  out.append(digits, std::to_chars(digits, digits + sizeof digits, whole).ptr);
  if (frac == 0) return;
  for (int i = 14; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  int n = 15;
  while (digits[n - 1] == '0') --n;
  out.push_back('.');
  out.append(digits, static_cast<std::size_t>(n));
}

JsonPulseWriter::~JsonPulseWriter() { flush(); }

void JsonPulseWriter::flush() {
  if (!buf_.empty()) std::fwrite(buf_.data(), 1, buf_.size(), out_);
  buf_.clear();
}

void JsonPulseWriter::on_start(const std::string& signal, Timescale ts) {
  ts_ = ts;
  fmt::print(out_, "{{\n  \"file\": {},\n  \"signal\": {},\n  \"pulses\": [", json(file_).dump(-1, ' ', false, kInvalidUtf8), json(signal).dump(-1, ' ', false, kInvalidUtf8));
}

void JsonPulseWriter::on_pulse(const Pulse& p) {
  buf_ += first_ ? "\n    {\"rise_s\":" : ",\n    {\"rise_s\":";
  append_seconds(buf_, p.rise, ts_);
  buf_ += ",\"fall_s\":";
  append_seconds(buf_, p.fall, ts_);
  buf_ += ",\"width_s\":";
  append_seconds(buf_, p.width(), ts_);
  buf_ += ",\"period_s\":";
  if (p.period >= 0) {
    append_seconds(buf_, p.period, ts_);
    // duty as an exact ratio to 9 decimals
    const auto ppb = p.width() < (Tick{1} << 33)
                         ? static_cast<std::uint64_t>(p.width() * 1'000'000'000 / p.period)
                         : static_cast<std::uint64_t>(static_cast<__int128>(p.width()) * 1'000'000'000 / p.period);
    char d[12] = {'0', '.'};
    std::uint64_t f = ppb % 1'000'000'000;  // ppb / 1e9 is 0, or 1 for a duty of 100 %
    d[0] = static_cast<char>('0' + ppb / 1'000'000'000);
    for (int i = 10; i >= 2; --i, f /= 10) d[i] = static_cast<char>('0' + f % 10);
    buf_ += ",\"duty\":";
    buf_.append(d, 11);
  } else {
    buf_ += "null,\"duty\":null";
  }
  char ln[16];
  buf_ += ",\"line\":";
  buf_.append(ln, std::to_chars(ln, ln + sizeof ln, p.line).ptr);
  buf_ += '}';
  first_ = false;
  if (buf_.size() > (1u << 16)) flush();
}

void JsonPulseWriter::finish(const FileResult& r) {
  flush();
  json j = result_json(r, nullptr);
  j.erase("file");
  j.erase("signal");
  std::string rest = j.dump(2, ' ', false, kInvalidUtf8);  // "{\n  \"count\": …\n}"
  fmt::print(out_, "\n  ],\n{}", std::string_view(rest).substr(2));
  std::fputc('\n', out_);
}

json track_json(const FileResult& r) {
  const DisplacementFigures& d = *r.displacement;
  auto xy = [](Vec2 p) { return json::array({p.x, p.y}); };
  json t = {{"world", valid_utf8(d.world)},
            {"world_file", valid_utf8(d.world_file)},
            {"x_signal", valid_utf8(d.x_signal)},
            {"y_signal", valid_utf8(d.y_signal)},
            {"poses", d.poses},
            {"predicted_by", "the capture's pose: scripts/corridor's is the kinematic bicycle model's prediction, not a measurement"},
            {"radius_m", d.radius_m},
            {"goal_x_m", d.goal_x_m},
            {"timeout_s", seconds_from_femtos(d.timeout)},
            {"min_clearance_m", d.min_clearance_m ? json(*d.min_clearance_m) : json(nullptr)}};
  if (d.poses) {
    t["from_s"] = r.timescale.seconds(d.first);
    t["to_s"] = r.timescale.seconds(d.last);
    t["start_m"] = xy(d.start);
    t["end_m"] = xy(d.end);
    t["travelled_m"] = d.travelled_m;
    t["least_clearance"] = {{"m", d.least_clearance_m}, {"at_s", r.timescale.seconds(d.least_at)}, {"where_m", xy(d.least_where)},
                            {"wall_line", d.least_wall_line}};
    t["contacts"] = d.contacts;
    t["touching_s"] = r.timescale.seconds(d.touching);
    t["goal_at_s"] = d.goal_at ? json(r.timescale.seconds(*d.goal_at)) : json(nullptr);
  }
  return t;
}

void track_violation_json(const Violation& v, json& e) {
  if (v.rule != Rule::collision && v.rule != Rule::clearance && v.rule != Rule::progress) return;
  e["where_m"] = json::array({v.x_m, v.y_m});
  e["world_line"] = v.world_line;
  if (v.rule == Rule::clearance) {
    e["clearance_m"] = v.metres;
    e["min_clearance_m"] = v.metres_limit;
  }
  if (v.rule == Rule::progress) e["goal_x_m"] = v.metres;
}

json track_rules_json(const FileResult& r) {
  json t = r.displacement ? track_json(r) : json::object();
  t["verdict"] = std::string(r.verdict());
  json rules = json::array(), counts = json::object(), list = json::array(), not_judged = json::object();
  for (Rule rule : {Rule::collision, Rule::clearance, Rule::progress}) {
    const auto i = static_cast<std::size_t>(rule);
    if (r.checked[i]) {
      rules.push_back(rule_name(rule));
      counts[std::string(rule_name(rule))] = r.violations.count(rule);
    }
    if (!r.not_judged[i].empty()) not_judged[std::string(rule_name(rule))] = valid_utf8(r.not_judged[i]);
  }
  for (const Violation& v : r.violations.kept()) {
    json e = {{"rule", rule_name(v.rule)}, {"at_s", r.timescale.seconds(v.at)}, {"message", valid_utf8(violation_line(r, v))}};
    track_violation_json(v, e);
    list.push_back(e);
  }
  t["rules"] = rules;
  t["violation_counts"] = counts;
  t["not_judged"] = not_judged;
  t["violations"] = list;
  return t;
}

}  // namespace servoscope

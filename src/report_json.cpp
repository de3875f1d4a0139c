#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "servoscope/report.hpp"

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

json result_json(const FileResult& r, bool with_checks) {
  const double tick = r.timescale.tick_seconds();
  json j{{"file", r.file},
         {"format", r.format},
         {"signal", r.signal},
         {"timescale_s", tick},
         {"resolution_s", tick},
         {"start_s", r.timescale.seconds(r.start)},
         {"end_s", r.timescale.seconds(r.end)},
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
  json warnings = json::array();
  for (auto& w : r.warnings.list()) warnings.push_back({{"line", w.at.line}, {"message", w.message}});
  j["warnings"] = warnings;
  if (!with_checks) return j;
  j["verdict"] = r.passed() ? "pass" : "fail";
  json rules = json::array(), counts = json::object(), list = json::array();
  for (std::size_t i = 0; i < kRuleCount; ++i) {
    const Rule rule = static_cast<Rule>(i);
    if (r.checked[i]) rules.push_back(rule_name(rule));
    counts[std::string(rule_name(rule))] = r.violations.count(rule);
  }
  for (auto& v : r.violations.kept())
    list.push_back({{"rule", rule_name(v.rule)},
                    {"at_s", r.timescale.seconds(v.at)},
                    {"measured", r.timescale.seconds(v.measured)},
                    {"limit", seconds_from_femtos(v.limit)},
                    {"relation", std::string(1, v.relation)},
                    {"line", v.line ? json(v.line) : json(nullptr)}});
  j["rules"] = rules;
  j["violations"] = list;
  j["violation_counts"] = counts;
  j["violations_truncated"] = list.size() < r.violations.total();
  return j;
}

}  // namespace

std::string json_result(const FileResult& r, bool with_checks) { return result_json(r, with_checks).dump(2); }

std::string json_results(const std::vector<FileOutcome>& outcomes, bool with_checks) {
  json all = json::array();
  for (auto& o : outcomes) {
    if (o.result) all.push_back(result_json(*o.result, with_checks));
    else all.push_back({{"file", o.file}, {"error", o.error}, {"verdict", "error"}});
  }
  return (all.size() == 1 ? all[0] : all).dump(2);
}

void JsonPulseWriter::on_start(const std::string& signal, Timescale ts) {
  ts_ = ts;
  fmt::print(out_, "{{\n  \"file\": {},\n  \"signal\": {},\n  \"pulses\": [", json(file_).dump(), json(signal).dump());
}

void JsonPulseWriter::on_pulse(const Pulse& p) {
  const double rise = ts_.seconds(p.rise), fall = ts_.seconds(p.fall), width = ts_.seconds(p.width());
  if (p.period >= 0)
    fmt::print(out_, "{}\n    {{\"rise_s\":{},\"fall_s\":{},\"width_s\":{},\"period_s\":{},\"duty\":{},\"line\":{}}}",
               first_ ? "" : ",", rise, fall, width, ts_.seconds(p.period),
               static_cast<double>(p.width()) / static_cast<double>(p.period), p.line);
  else
    fmt::print(out_, "{}\n    {{\"rise_s\":{},\"fall_s\":{},\"width_s\":{},\"period_s\":null,\"duty\":null,\"line\":{}}}",
               first_ ? "" : ",", rise, fall, width, p.line);
  first_ = false;
}

void JsonPulseWriter::finish(const FileResult& r) {
  json j = result_json(r, false);
  j.erase("file");
  j.erase("signal");
  std::string rest = j.dump(2);  // "{\n  \"count\": …\n}"
  fmt::print(out_, "\n  ],\n{}", std::string_view(rest).substr(2));
  std::fputc('\n', out_);
}

}  // namespace servoscope

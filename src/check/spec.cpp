#include "servoscope/check/spec.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "toml_guard.hpp"
#include "toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string_view>
#include <toml++/toml.h>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/serial/dynamixel.hpp"

namespace servoscope {
namespace {

DynamixelSpec parse_dynamixel(const TomlReader& r, const toml::table& t) {
  r.only(t, "dynamixel", {"id", "baud", "baud_tolerance_pct", "position_max", "position_max_deg", "cw_limit", "ccw_limit",
                          "position_tolerance",
                          "update_ms", "update_min_ms", "update_max_ms", "max_gap_ms", "status", "return_delay_us",
                          "return_tolerance_us", "min_goals"});
  DynamixelSpec d;
  auto whole = [&](std::string_view key, double lo, double hi, int& out) {
    if (auto v = r.number(t, "dynamixel", key, false)) {
      if (*v < lo || *v > hi || *v != std::floor(*v))
        r.fail(r.last(), fmt::format("dynamixel.{} must be a whole number {}..{}", key, lo, hi));
      out = static_cast<int>(*v);
    }
  };
  whole("id", 0, 253, d.id);
  if (auto v = r.number(t, "dynamixel", "baud", false)) {
    if (*v < 1000 || *v > 4.5e6) r.fail(r.last(), "dynamixel.baud must be 1000..4500000 (the AX-12A runs 7843..1000000)");
    d.baud = *v;
  }
  if (auto v = r.number(t, "dynamixel", "baud_tolerance_pct", false)) {
    if (*v <= 0 || *v >= 50) r.fail(r.last(), "dynamixel.baud_tolerance_pct must be above 0 and below 50");
    d.baud_tolerance = *v / 100;
  }
  whole("position_max", 1, 65535, d.positions.max);
  if (auto v = r.number(t, "dynamixel", "position_max_deg", false)) {
    if (!(*v > 0) || *v > 360) r.fail(r.last(), "dynamixel.position_max_deg must be above 0 and at most 360");
    d.positions.max_deg = *v;
  }
  const int top = d.positions.max;
  d.ccw_limit = top;
  whole("cw_limit", 0, top, d.cw_limit);
  whole("ccw_limit", 0, top, d.ccw_limit);
  if (d.ccw_limit <= d.cw_limit)
    r.fail(&t, "[dynamixel] needs cw_limit < ccw_limit (both 0 is the wheel mode, which has no goal position)");
  whole("position_tolerance", 0, top, d.position_tolerance);
  auto mn = r.duration(t, "dynamixel", "update_min_ms", 1e-3, false);
  auto mx = r.duration(t, "dynamixel", "update_max_ms", 1e-3, false);
  if (auto nom = r.duration(t, "dynamixel", "update_ms", 1e-3, false)) d.update_nominal = *nom;
  if (mn || mx) {
    if (!mn || !mx) r.fail(&t, "[dynamixel] needs both update_min_ms and update_max_ms");
    if (*mx < *mn) r.fail(&t, "dynamixel.update_max_ms must not be below update_min_ms");
    d.has_update = true;
    d.update_min = *mn;
    d.update_max = *mx;
  }
  if (auto gap = r.duration(t, "dynamixel", "max_gap_ms", 1e-3, false)) {
    if (d.has_update && *gap < d.update_max) r.fail(r.last(), "dynamixel.max_gap_ms must not be below update_max_ms");
    d.has_gap = true;
    d.max_gap = *gap;
  }
  if (const toml::node* n = t.get("status")) {
    if (!n->is_boolean()) r.fail(n, "dynamixel.status must be true or false");
    d.status = n->as_boolean()->get();
  }
  if (auto v = r.duration(t, "dynamixel", "return_delay_us", 1e-6, false, true)) {
    if (*v > 508'000'000'000) r.fail(r.last(), "dynamixel.return_delay_us is at most 508 (254 units of 2 us)");
    d.return_delay = *v;
  }
  if (auto v = r.duration(t, "dynamixel", "return_tolerance_us", 1e-6, false, true)) d.return_tolerance = *v;
  if (auto v = r.number(t, "dynamixel", "min_goals", false)) {
    if (*v < 1 || *v > 1e12 || *v != std::floor(*v)) r.fail(r.last(), "dynamixel.min_goals must be a whole number from 1");
    d.min_goals = static_cast<std::uint64_t>(*v);
  }
  return d;
}

// The [servo] keys a PWM servo and a bus servo share: its name, dead time,
// stall current, start and reach tolerance (each caller then holds the
// tolerance to its own deadband).
void servo_common(const TomlReader& r, const toml::table& t, ServoSpec& v) {
  v.line = static_cast<std::uint32_t>(t.source().begin.line);
  if (const toml::node* n = t.get("model")) {
    if (!n->is_string()) r.fail(n, "servo.model must be a string");
    v.model = n->as_string()->get();
  }
  if (auto d = r.duration(t, "servo", "dead_time_ms", 1e-3, false, true)) {
    if (*d > 1'000'000'000'000'000) r.fail(r.last(), "servo.dead_time_ms must be at most 1000 ms");
    v.dead_time = *d;
  }
  if (auto a = r.number(t, "servo", "stall_current_a", false)) {
    if (!(*a > 0) || *a > 1000) r.fail(r.last(), "servo.stall_current_a must be above 0 and at most 1000 A");
    v.stall_current_a = *a;
  }
  if (auto a = r.number(t, "servo", "start_deg", false)) v.start_deg = *a;
  if (auto a = r.number(t, "servo", "reach_tolerance_deg", false)) {
    if (!(*a > 0) || *a > 90) r.fail(r.last(), "servo.reach_tolerance_deg must be above 0 and at most 90");
    v.reach_tolerance_deg = *a;
  }
}

// [servo]: the servo's mechanics (horn/servo.hpp). The map defaults to the
// spec's own [pulse] and [angle]; speed, stops and deadband have no honest
// default and must be given.
ServoSpec parse_servo(const TomlReader& r, const toml::table& t, const Spec& s) {
  r.only(t, "servo", {"model", "pulse_us", "angle_deg", "centre_us", "centre_deg", "deg_per_us", "accept_us", "stops_deg",
                      "s_per_60deg", "rated_voltage", "deadband_us", "deadband_is", "dead_time_ms", "stall_current_a",
                      "start_deg", "max_stall_ms", "reach_tolerance_deg", "max_buzz_ms"});
  ServoSpec v;
  servo_common(r, t, v);
  // a pair of numbers [low, high]
  auto pair = [&](std::string_view key) -> std::optional<std::pair<double, double>> {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2) r.fail(n, fmt::format("servo.{} must be a pair of numbers, [low, high]", key));
    double x[2];
    for (std::size_t i = 0; i < 2; ++i) {
      const toml::node& e = *a->get(i);
      if (auto k = e.as_integer()) x[i] = static_cast<double>(k->get());
      else if (auto f = e.as_floating_point()) x[i] = f->get();
      else r.fail(&e, fmt::format("servo.{} must be a pair of numbers", key));
      if (!std::isfinite(x[i])) r.fail(&e, fmt::format("servo.{} must be finite", key));
    }
    if (!(x[0] < x[1])) r.fail(n, fmt::format("servo.{} must be [low, high], low below high", key));
    return std::make_pair(x[0], x[1]);
  };
  auto micros = [&](double us, const toml::node* n, std::string_view key) {
    if (!(us > 0) || us > 100'000) r.fail(n, fmt::format("servo.{} must be above 0 and at most 100000 µs", key));
    return femtos_from_seconds(us * 1e-6);
  };
  // the map: two calibration points, or the centre and a slope, or the spec's
  v.pulse_a = s.pulse_min;
  v.pulse_b = s.pulse_max;
  v.angle_a = s.angle_min;
  v.angle_b = s.angle_max;
  const auto pulses = pair("pulse_us");
  const auto angles = pair("angle_deg");
  const bool centred = t.get("centre_us") || t.get("centre_deg") || t.get("deg_per_us");
  if (pulses.has_value() != angles.has_value())
    r.fail(&t, "[servo] needs pulse_us and angle_deg together: two calibration points, [low, high] each");
  if (pulses && centred) r.fail(&t, "[servo] gives its map once: pulse_us and angle_deg, or centre_us, centre_deg and deg_per_us");
  if (pulses) {
    v.pulse_a = micros(pulses->first, t.get("pulse_us"), "pulse_us");
    v.pulse_b = micros(pulses->second, t.get("pulse_us"), "pulse_us");
    v.angle_a = angles->first;
    v.angle_b = angles->second;
  } else if (centred) {
    auto c = r.number(t, "servo", "centre_us", true);
    const Femtos centre = micros(*c, r.last(), "centre_us");
    const double centre_deg = *r.number(t, "servo", "centre_deg", true);
    const double slope = *r.number(t, "servo", "deg_per_us", true);
    if (slope == 0 || std::fabs(slope) > 10) r.fail(r.last(), "servo.deg_per_us must be non-zero and at most 10 in size");
    // two points 500 µs either side of the centre, on the slope
    v.pulse_a = centre - 500'000'000'000;
    v.pulse_b = centre + 500'000'000'000;
    v.angle_a = centre_deg - 500 * slope;
    v.angle_b = centre_deg + 500 * slope;
  }
  if (auto a = pair("accept_us")) {
    v.accept_min = micros(a->first, t.get("accept_us"), "accept_us");
    v.accept_max = micros(a->second, t.get("accept_us"), "accept_us");
  } else {
    v.accept_min = std::min(v.accept_min, s.pulse_min);
    v.accept_max = std::max(v.accept_max, s.pulse_max);
  }
  const auto stops = pair("stops_deg");
  if (!stops) r.fail(&t, "[servo] needs stops_deg = [low, high], the mechanical stops in degrees");
  v.stop_min = stops->first;
  v.stop_max = stops->second;
  const double per60 = *r.number(t, "servo", "s_per_60deg", true);
  if (!(per60 > 0) || per60 > 100) r.fail(r.last(), "servo.s_per_60deg must be above 0 and at most 100 (seconds for 60°, no load)");
  v.speed_deg_s = 60 / per60;
  if (auto volts = r.number(t, "servo", "rated_voltage", false)) {
    if (!(*volts > 0) || *volts > 100) r.fail(r.last(), "servo.rated_voltage must be above 0 and at most 100 V");
    v.rated_voltage = *volts;
  }
  const double db = *r.number(t, "servo", "deadband_us", true);
  const toml::node* db_node = r.last();
  if (db < 0 || db > 1000) r.fail(db_node, "servo.deadband_us must be 0..1000 µs");
  const toml::node* kind = t.get("deadband_is");
  if (!kind) r.fail(db_node, "[servo] needs deadband_is = \"total\" or \"plus_minus\": makers quote the deadband both ways");
  const auto k = kind->value<std::string>();
  if (k != "total" && k != "plus_minus") r.fail(kind, "servo.deadband_is must be \"total\" or \"plus_minus\"");
  v.deadband = femtos_from_seconds((k == "total" ? db / 2 : db) * 1e-6);
  if (auto d = r.duration(t, "servo", "max_stall_ms", 1e-3, false, true)) v.max_stall = *d;
  if (auto d = r.duration(t, "servo", "max_buzz_ms", 1e-3, false, true)) v.max_buzz = *d;
  // inside the deadband the servo does not move, so a tolerance below it
  // would fail a servo that is doing what it should
  if (v.reach_tolerance_deg < v.deadband_deg())
    r.fail(t.get("reach_tolerance_deg") ? t.get("reach_tolerance_deg") : db_node,
           fmt::format("servo.reach_tolerance_deg ({:g}°) is below the deadband's ±{:.3g}°, within which the servo does not move",
                       v.reach_tolerance_deg, v.deadband_deg()));
  return v;
}

// [servo] beside [dynamixel]: the AX-12A's mechanics as its control table
// gives them (docs/dynamixel.md). The goal positions are the commands, the
// angle limits the stops, the compliance margin the deadband.
ServoSpec parse_bus_servo(const TomlReader& r, const toml::table& t, const DynamixelSpec& d) {
  r.only(t, "servo", {"model", "max_rpm", "rated_voltage", "rpm_per_unit", "moving_speed", "compliance_margin",
                      "dead_time_ms", "stall_current_a", "start_deg", "reach_tolerance_deg"});
  ServoSpec v;
  servo_common(r, t, v);
  const double rpm = *r.number(t, "servo", "max_rpm", true);
  if (!(rpm > 0) || rpm > 10000) r.fail(r.last(), "servo.max_rpm must be above 0 and at most 10000 (the no-load speed)");
  const double per_unit = r.number(t, "servo", "rpm_per_unit", false).value_or(0.111);
  if (!(per_unit > 0) || per_unit > 100) r.fail(r.last(), "servo.rpm_per_unit must be above 0 and at most 100");
  double speed_rpm = rpm;
  if (auto m = r.number(t, "servo", "moving_speed", false)) {
    if (*m < 0 || *m > 1023 || *m != std::floor(*m)) r.fail(r.last(), "servo.moving_speed must be a whole number 0..1023 (0: the maximum)");
    if (*m > 0) speed_rpm = std::min(rpm, *m * per_unit);  // above the no-load speed the servo cannot go
  }
  v.speed_deg_s = speed_rpm * 6;
  if (auto volts = r.number(t, "servo", "rated_voltage", false)) {
    if (!(*volts > 0) || *volts > 100) r.fail(r.last(), "servo.rated_voltage must be above 0 and at most 100 V");
    v.rated_voltage = *volts;
  }
  double margin = 1;  // the AX-12A's default CW/CCW Compliance Margin
  if (auto m = r.number(t, "servo", "compliance_margin", false)) {
    if (*m < 0 || *m > 255 || *m != std::floor(*m)) r.fail(r.last(), "servo.compliance_margin must be a whole number 0..255 (units)");
    margin = *m;
  }
  v.deadband_angle = margin * d.positions.max_deg / d.positions.max;
  v.stop_min = d.positions.degrees(d.cw_limit);
  v.stop_max = d.positions.degrees(d.ccw_limit);
  if (v.reach_tolerance_deg < *v.deadband_angle)
    r.fail(&t, fmt::format("servo.reach_tolerance_deg ({:g}°) is below the compliance margin's ±{:.3g}°, within which the "
                           "servo does not move", v.reach_tolerance_deg, *v.deadband_angle));
  return v;
}

}  // namespace

Spec load_spec(const std::string& path) { return parse_spec(read_toml_file(path, "spec"), path); }

Spec parse_spec(const std::string& text, const std::string& path) {
  const toml::table root = parse_toml(text, path, "spec");
  TomlReader r(path);
  Spec s;
  s.path = path;
  r.only(root, "", {"name", "description", "manufacturer", "pulse", "period", "angle", "end_angle", "para", "evidence", "regression",
                    "state", "dynamixel", "servo", "displacement"});
  if (auto* n = root.get("name")) {
    if (!n->is_string()) r.fail(n, "name must be a string");
    s.name = n->as_string()->get();
  }

  if (const toml::table* dxl = r.section(root, "dynamixel", false)) {
    // a serial servo has no pulses: its timing is the bus's, in [dynamixel]
    for (const char* k : {"pulse", "period", "angle"})
      if (const toml::node* n = root.get(k))
        r.fail(n, fmt::format("[{}] describes a PWM servo; a spec with [dynamixel] gives its timing there", k));
    s.dynamixel = parse_dynamixel(r, *dxl);
    s.angle_min = 0;
    s.angle_max = s.dynamixel->positions.max_deg;  // its units' range, 0..300° on the AX-12A
  } else {
    const toml::table& pulse = *r.section(root, "pulse", true);
    r.only(pulse, "pulse", {"min_ms", "max_ms", "tolerance_us", "min_count"});
    s.pulse_min = *r.duration(pulse, "pulse", "min_ms", 1e-3, true);
    s.pulse_max = *r.duration(pulse, "pulse", "max_ms", 1e-3, true);
    if (s.pulse_max <= s.pulse_min) r.fail(r.last(), "pulse.max_ms must be greater than pulse.min_ms");
    s.tolerance = r.duration(pulse, "pulse", "tolerance_us", 1e-6, false, true).value_or(0);
    if (s.tolerance >= s.pulse_min) r.fail(r.last(), "pulse.tolerance_us must be smaller than pulse.min_ms");
    if (auto n = r.number(pulse, "pulse", "min_count", false)) {
      if (*n < 1 || *n > 1e12 || *n != std::floor(*n)) r.fail(r.last(), "pulse.min_count must be a whole number from 1");
      s.min_pulses = static_cast<std::uint64_t>(*n);
    }

    if (auto* period = r.section(root, "period", false)) {
      r.only(*period, "period", {"nominal_ms", "min_ms", "max_ms", "max_gap_ms"});
      auto mn = r.duration(*period, "period", "min_ms", 1e-3, false);
      auto mx = r.duration(*period, "period", "max_ms", 1e-3, false);
      auto nom = r.duration(*period, "period", "nominal_ms", 1e-3, false);
      if (mn || mx) {
        if (!mn || !mx) r.fail(period, "[period] needs both min_ms and max_ms");
        if (*mx < *mn) r.fail(period, "period.max_ms must not be below period.min_ms");
        if (nom && (*nom < *mn || *nom > *mx)) r.fail(period, "period.nominal_ms must lie within min_ms..max_ms");
        if (*mn <= s.pulse_max) r.fail(period, "period.min_ms must be longer than pulse.max_ms");
        s.has_period = true;
        s.period_min = *mn;
        s.period_max = *mx;
        s.period_nominal = nom.value_or((*mn + *mx) / 2);
      }
      if (auto gap = r.duration(*period, "period", "max_gap_ms", 1e-3, false)) {
        if (s.has_period && *gap < s.period_max) r.fail(r.last(), "period.max_gap_ms must not be below period.max_ms");
        s.has_gap = true;
        s.max_gap = *gap;
      }
    }

    if (auto* angle = r.section(root, "angle", false)) {
      r.only(*angle, "angle", {"min_deg", "max_deg"});
      s.angle_min = r.number(*angle, "angle", "min_deg", false).value_or(0.0);
      s.angle_max = r.number(*angle, "angle", "max_deg", false).value_or(180.0);
      if (s.angle_max == s.angle_min) r.fail(angle, "angle.min_deg and angle.max_deg must differ");
    }
  }

  if (const toml::table* servo = r.section(root, "servo", false)) {
    s.servo = s.dynamixel ? parse_bus_servo(r, *servo, *s.dynamixel) : parse_servo(r, *servo, s);
  }

  if (auto* d = r.section(root, "displacement", false)) {
    r.only(*d, "displacement", {"min_clearance_m"});
    s.displacement_line = static_cast<std::uint32_t>(d->source().begin.line);
    if (auto v = r.number(*d, "displacement", "min_clearance_m", false)) {
      if (*v < 0 || *v > 100) r.fail(r.last(), "displacement.min_clearance_m must be 0..100 (metres)");
      s.min_clearance_m = *v;
    }
  }

  if (auto* end = r.section(root, "end_angle", false)) {
    r.only(*end, "end_angle", {"zone_deg", "max_dwell_s"});
    s.zone_deg = *r.number(*end, "end_angle", "zone_deg", true);
    if (s.zone_deg < 0 || s.zone_deg * 2 >= std::fabs(s.angle_max - s.angle_min))
      r.fail(r.last(), "end_angle.zone_deg must be ≥ 0 and less than half the angle range");
    s.max_dwell = *r.duration(*end, "end_angle", "max_dwell_s", 1.0, true);
    s.has_end_dwell = true;
  }

  if (auto* rg = r.section(root, "regression", false)) {
    r.only(*rg, "regression", {"mean_shift_us", "extreme_shift_us", "jitter_increase_us", "settling_increase_ms"});
    if (auto v = r.duration(*rg, "regression", "mean_shift_us", 1e-6, false, true)) s.max_mean_shift = *v;
    if (auto v = r.duration(*rg, "regression", "extreme_shift_us", 1e-6, false, true)) s.max_extreme_shift = *v;
    if (auto v = r.duration(*rg, "regression", "jitter_increase_us", 1e-6, false, true)) s.max_jitter_increase = *v;
    if (auto v = r.duration(*rg, "regression", "settling_increase_ms", 1e-3, false, true)) s.max_settling_increase = *v;
  }
  if (auto* pa = r.section(root, "para", false)) {
    r.only(*pa, "para", {"upper_certainty", "lower_certainty", "upper_contradiction", "lower_contradiction", "chain",
                         "latency_periods"});
    auto control = [&](std::string_view key, int16_t& out) {
      if (auto v = r.number(*pa, "para", key, false)) {
        if (*v < -1 || *v > 1) r.fail(r.last(), fmt::format("para.{} = {} is outside [-1, 1]", key, *v));
        out = static_cast<int16_t>(std::lround(*v * 1000));
        if (std::fabs(*v * 1000 - out) > 1e-6) r.fail(r.last(), fmt::format("para.{} has more than 3 decimals", key));
      }
    };
    control("upper_certainty", s.control.c1);
    control("lower_certainty", s.control.c2);
    control("upper_contradiction", s.control.c3);
    control("lower_contradiction", s.control.c4);
    if (s.control.c2 >= s.control.c1 || s.control.c4 >= s.control.c3)
      r.fail(pa, "[para] needs lower_certainty < upper_certainty and lower_contradiction < upper_contradiction");
    if (auto* n = pa->get("chain")) {
      auto v = n->value<std::string>();
      if (v == "canonical") s.chain = para::Chain::canonical;
      else if (v == "seed") s.chain = para::Chain::seed;
      else r.fail(n, "para.chain must be \"canonical\" or \"seed\"");
    }
    if (auto v = r.number(*pa, "para", "latency_periods", false)) {
      if (*v < 0 || *v > 100 || *v != std::floor(*v)) r.fail(r.last(), "para.latency_periods must be a whole number 0..100");
      s.latency_periods = static_cast<int>(*v);
    }
  }

  if (auto* ev = r.section(root, "evidence", false)) {
    r.only(*ev, "evidence", {"proposition", "right", "left", "min_range", "max_range", "unit", "combine"});
    if (auto* n = ev->get("proposition")) s.evidence.proposition = n->value<std::string>().value_or("");
    auto names = [&](std::string_view key, std::vector<std::string>& out) {
      const toml::node* n = ev->get(key);
      if (!n) return;
      const toml::array* a = n->as_array();
      if (!a || a->empty()) r.fail(n, fmt::format("evidence.{} must be a list of sensor column names", key));
      for (auto& e : *a) {
        if (!e.is_string()) r.fail(&e, fmt::format("evidence.{} must list names as strings", key));
        out.push_back(e.as_string()->get());
      }
    };
    names("right", s.evidence.right);
    names("left", s.evidence.left);
    if (s.evidence.right.empty() != s.evidence.left.empty()) r.fail(ev, "[evidence] needs both right and left, or neither");
    if (auto v = r.number(*ev, "evidence", "min_range", false)) s.evidence.min_range = std::llround(*v * 1000);
    if (auto v = r.number(*ev, "evidence", "max_range", false)) s.evidence.max_range = std::llround(*v * 1000);
    if (s.evidence.min_range < 0 || s.evidence.max_range <= s.evidence.min_range)
      r.fail(ev, "[evidence] needs 0 <= min_range < max_range");
    if (auto* n = ev->get("unit")) s.evidence.unit = n->value<std::string>().value_or("cm");
    if (auto* n = ev->get("combine")) {
      auto v = n->value<std::string>();
      if (v == "min") s.evidence.mean = false;
      else if (v == "mean") s.evidence.mean = true;
      else r.fail(n, "evidence.combine must be \"min\" or \"mean\"");
    }
  }

  if (const toml::node* st = root.get("state")) {
    const toml::array* arr = st->as_array();
    if (!arr) r.fail(st, "state entries are written [[state]]");
    for (auto& e : *arr) {
      const toml::table* t = e.as_table();
      if (!t) r.fail(&e, "state entries are written [[state]]");
      // what every state has: its id (once) and its action
      auto common = [&](std::initializer_list<std::string_view> keys) {
        r.only(*t, "[state]", keys);
        StateSpec ss;
        ss.line = static_cast<std::uint32_t>(t->source().begin.line);
        auto id = r.number(*t, "[state]", "id", true);
        if (*id < 1 || *id > 12 || *id != std::floor(*id)) r.fail(r.last(), fmt::format("state id {} is not 1..12", *id));
        ss.id = static_cast<int>(*id);
        if (s.state(ss.id)) r.fail(r.last(), fmt::format("state {} is defined twice", ss.id));
        if (auto* n = t->get("action")) ss.action = n->value<std::string>().value_or("");
        return ss;
      };
      if (s.dynamixel) {
        StateSpec ss = common({"id", "action", "angle_deg", "position", "position_tolerance"});
        auto angle = r.number(*t, "[state]", "angle_deg", false);
        auto pos = r.number(*t, "[state]", "position", false);
        if (angle.has_value() == pos.has_value()) r.fail(t, fmt::format("state {} needs angle_deg or position (one of them)", ss.id));
        const dxl::PositionMap& map = s.dynamixel->positions;
        if (angle) {
          if (*angle < 0 || *angle > map.max_deg)
            r.fail(t, fmt::format("state {}: angle_deg {} is outside the servo's 0..{}°", ss.id, *angle, map.max_deg));
          ss.angle_deg = *angle;
          ss.position = map.units_of(*angle);
        } else {
          if (*pos < 0 || *pos > map.max || *pos != std::floor(*pos))
            r.fail(t, fmt::format("state {}: position must be a whole 0..{}", ss.id, map.max));
          ss.position = static_cast<int>(*pos);
          ss.angle_deg = map.degrees(ss.position);
        }
        if (ss.position < s.dynamixel->cw_limit || ss.position > s.dynamixel->ccw_limit)
          r.fail(t, fmt::format("state {} asks for position {}, outside the angle limits {}..{}", ss.id, ss.position,
                                s.dynamixel->cw_limit, s.dynamixel->ccw_limit));
        ss.position_tolerance = s.dynamixel->position_tolerance;
        if (auto v = r.number(*t, "[state]", "position_tolerance", false)) {
          if (*v < 0 || *v > map.max || *v != std::floor(*v)) r.fail(r.last(), "position_tolerance must be a whole number of units");
          ss.position_tolerance = static_cast<int>(*v);
        }
        s.states.push_back(ss);
        continue;
      }
      StateSpec ss = common({"id", "action", "angle_deg", "width_ms", "tolerance_us"});
      auto angle = r.number(*t, "[state]", "angle_deg", false);
      auto width = r.duration(*t, "[state]", "width_ms", 1e-3, false);
      if (angle.has_value() == width.has_value()) r.fail(t, fmt::format("state {} needs angle_deg or width_ms (one of them)", ss.id));
      if (angle) {
        ss.angle_deg = *angle;
        const double frac = (*angle - s.angle_min) / (s.angle_max - s.angle_min);
        ss.width = s.pulse_min + static_cast<Femtos>(std::llround(frac * static_cast<double>(s.pulse_max - s.pulse_min)));
      } else {
        ss.width = *width;
      }
      ss.tolerance = r.duration(*t, "[state]", "tolerance_us", 1e-6, false, true).value_or(s.tolerance);
      if (ss.width < s.pulse_min || ss.width > s.pulse_max)
        r.fail(t, fmt::format("state {} asks for {:g} ms, outside the manufacturer's {:g}..{:g} ms", ss.id,
                              seconds_from_femtos(ss.width) * 1e3, seconds_from_femtos(s.pulse_min) * 1e3,
                              seconds_from_femtos(s.pulse_max) * 1e3));
      s.states.push_back(ss);
    }
    std::sort(s.states.begin(), s.states.end(), [](auto& a, auto& b) { return a.id < b.id; });
  }
  return s;
}

const StateSpec* Spec::state(int id) const {
  for (auto& st : states)
    if (st.id == id) return &st;
  return nullptr;
}

double Spec::angle_of(double width_s) const {
  const double lo = seconds_from_femtos(pulse_min), hi = seconds_from_femtos(pulse_max);
  return angle_min + (width_s - lo) / (hi - lo) * (angle_max - angle_min);
}

Femtos Spec::end_zone_width() const {
  const double frac = zone_deg / std::fabs(angle_max - angle_min);
  return static_cast<Femtos>(std::llround(frac * static_cast<double>(pulse_max - pulse_min)));
}

}  // namespace servoscope

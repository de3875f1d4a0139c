#include "servoscope/generate/schedule.hpp"

#include "servoscope/base/units.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "servoscope/para/para.hpp"
#include "servoscope/read/sensor_log.hpp"

namespace servoscope {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// One segment's text, e.g. "2s angle=180", located at line/col.
class SegmentParser {
 public:
  SegmentParser(std::string_view text, Location at) : text_(text), at_(std::move(at)) {}

  Segment parse() {
    Segment s;
    s.at = at_;
    // the duration: up to the first blank or comma
    std::size_t end = text_.find_first_of(" \t,");
    std::string_view dur = text_.substr(0, end);
    auto d = parse_duration(dur);
    if (!d || *d <= 0) fail(0, fmt::format("'{}' is not a duration such as 0.5s, 100ms or 250us", dur));
    s.duration = *d;
    std::size_t pos = end == std::string_view::npos ? text_.size() : end;
    while (pos < text_.size() && (is_space(text_[pos]) || text_[pos] == ',')) ++pos;
    std::string_view cmd = trim(text_.substr(pos));
    if (cmd.empty()) fail(pos, "a duration needs a command: angle=DEG, width=DURATION, state=N or off");
    if (cmd == "off") {
      s.kind = Segment::Kind::off;
      return s;
    }
    auto eq = cmd.find('=');
    if (eq == std::string_view::npos)
      fail(pos, fmt::format("'{}' is not a command: use angle=DEG, width=DURATION, state=N or off", cmd));
    std::string_view key = trim(cmd.substr(0, eq)), value = trim(cmd.substr(eq + 1));
    const std::size_t vcol = pos + eq + 1;
    if (key == "angle") {
      if (value.ends_with("deg")) value.remove_suffix(3);
      double a = 0;
      auto r = std::from_chars(value.data(), value.data() + value.size(), a);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size() || !std::isfinite(a))
        fail(vcol, fmt::format("'{}' is not an angle in degrees", value));
      s.kind = Segment::Kind::angle;
      s.angle_deg = a;
    } else if (key == "width") {
      auto w = parse_duration(value);
      if (!w || *w <= 0) fail(vcol, fmt::format("'{}' is not a pulse width such as 1.5ms", value));
      s.kind = Segment::Kind::width;
      s.width = *w;
    } else if (key == "state") {
      int n = 0;
      auto r = std::from_chars(value.data(), value.data() + value.size(), n);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size() || n < 1 || n > para::kStates)
        fail(vcol, fmt::format("'{}' is not a Para-analyzer state 1..12", value));
      s.kind = Segment::Kind::state;
      s.state = n;
    } else {
      fail(pos, fmt::format("unknown command '{}': use angle=DEG, width=DURATION, state=N or off", key));
    }
    return s;
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    Location at = at_;
    at.col += static_cast<std::uint32_t>(offset);
    throw InputError(at, message);
  }
  std::string_view text_;
  Location at_;
};

}  // namespace

Schedule parse_schedule(std::string_view text, const std::string& name) {
  Schedule out;
  std::uint32_t line = 1;
  std::size_t line_start = 0, i = 0;
  auto take = [&](std::size_t b, std::size_t e) {
    std::string_view piece = text.substr(b, e - b);
    if (auto hash = piece.find('#'); hash != std::string_view::npos) piece = piece.substr(0, hash);
    std::size_t lead = 0;
    while (lead < piece.size() && is_space(piece[lead])) ++lead;
    piece = trim(piece);
    if (piece.empty()) return;
    // a CSV header row naming the columns
    if (out.empty() && (piece.starts_with("duration") || piece.starts_with("time"))) return;
    Location at{name, line, static_cast<std::uint32_t>(b - line_start + lead + 1)};
    if (out.size() >= kMaxSegments)
      throw InputError(at, fmt::format("more than {} segments: not a schedule servoscope draws (join repeated ones)",
                                       kMaxSegments));
    out.push_back(SegmentParser(piece, at).parse());
  };
  std::size_t seg_start = 0;
  bool in_comment = false;
  for (; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : '\n';
    if (c == '#') in_comment = true;
    if (c == '\n') {
      take(seg_start, i);
      ++line;
      line_start = seg_start = i + 1;
      in_comment = false;
    } else if (c == ';' && !in_comment) {
      take(seg_start, i);
      seg_start = i + 1;
    }
  }
  if (out.empty()) throw InputError({name, 0, 0}, "the schedule has no segments (e.g. '1s angle=90; 1s angle=180')");
  return out;
}

namespace {
constexpr std::uintmax_t kMaxScheduleBytes = 16u << 20;  // about 10^6 segments
}  // namespace

Schedule load_schedule(const std::string& file_or_text) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file_or_text, ec)) {
    // Inline text. A lone word that looks like a path is more likely a typo.
    if (file_or_text.find('=') == std::string::npos && file_or_text.find("off") == std::string::npos)
      throw InputError({file_or_text, 0, 0}, "no such schedule file, and not a schedule such as '1s angle=90'");
    return parse_schedule(file_or_text, "--schedule");
  }
  if (std::filesystem::file_size(file_or_text, ec) > kMaxScheduleBytes)
    throw InputError({file_or_text, 0, 0}, "a schedule file larger than 16 MiB: not a schedule");
  std::ifstream in(file_or_text, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in && !in.eof()) throw InputError({file_or_text, 0, 0}, "cannot read the schedule");
  return parse_schedule(ss.str(), file_or_text);
}

Schedule schedule_from_sensors(const std::string& path, const Spec& spec) {
  SensorLog log(path, spec.evidence);
  Schedule out;
  EvidenceRow row, prev;
  bool have = false;
  auto push = [&](const EvidenceRow& r, Femtos duration) {
    Segment s;
    s.at = {path, r.line, 0};
    s.duration = duration;
    s.state = para::state_of(r.mu, r.lambda, spec.control, spec.chain);
    s.kind = s.state == 0 ? Segment::Kind::off : Segment::Kind::state;
    // Merge rows that command the same thing into one segment.
    if (!out.empty() && out.back().kind == s.kind && out.back().state == s.state) {
      out.back().duration += duration;  // bounded: plan_pulses checks the total
    } else {
      if (out.size() >= kMaxSegments)
        throw InputError(s.at, fmt::format("more than {} changes of state: not a schedule servoscope draws "
                                           "(thin the log)", kMaxSegments));
      out.push_back(s);
    }
  };
  while (log.next(row)) {
    if (have && row.time > prev.time) {
      // the log's picoseconds in femtoseconds; a row hours on is beyond what
      // a schedule draws, and plan_pulses says so
      Femtos d;
      push(prev, __builtin_mul_overflow(row.time - prev.time, Femtos{1000}, &d) ? INT64_MAX / 4 : d);
    }
    prev = row;
    have = true;
  }
  if (!have) throw InputError({path, 0, 0}, "the sensor log has no rows");
  const Femtos frame = spec.has_period ? spec.period_nominal : femtos_from_seconds(20e-3);
  push(prev, frame);
  return out;
}

Femtos commanded_width(const Segment& s, const Spec& spec) {
  switch (s.kind) {
    case Segment::Kind::width:
      return s.width;
    case Segment::Kind::angle: {
      const double f = (s.angle_deg - spec.angle_min) / (spec.angle_max - spec.angle_min);
      return spec.pulse_min + static_cast<Femtos>(std::llround(f * static_cast<double>(spec.pulse_max - spec.pulse_min)));
    }
    case Segment::Kind::state: {
      const StateSpec* st = spec.state(s.state);
      if (!st) throw InputError(s.at, fmt::format("state={} but {} has no [[state]] with id = {}", s.state, spec.path, s.state));
      return st->width;
    }
    case Segment::Kind::off:
      break;
  }
  return 0;
}

}  // namespace servoscope

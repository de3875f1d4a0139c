// What a generated servo signal should command, segment by segment:
//   0.5s state=1; 2s angle=180; 100ms width=2.5ms; 60ms off
// Segments are separated by `;` or new lines, `#` starts a comment, and the
// duration may be followed by a comma (`2s, angle=90`), so a schedule can be
// written inline, as a text file, or as two-column CSV rows.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_GENERATE
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/base/time.hpp"

namespace servoscope {

struct Segment {
  enum class Kind { angle, width, state, off };
  Femtos duration = 0;
  Kind kind = Kind::off;
  double angle_deg = 0;  // Kind::angle
  Femtos width = 0;      // Kind::width
  int state = 0;         // Kind::state
  Location at;           // where the segment was written
};

using Schedule = std::vector<Segment>;

// A schedule holds at most this many segments (about 100 MB): more is an
// error at the first one too many, not memory exhausted.
inline constexpr std::size_t kMaxSegments = 1u << 20;

// Parses schedule text; `name` locates errors (a file name, or "--schedule").
// Throws InputError at the offending line and column.
Schedule parse_schedule(std::string_view text, const std::string& name);
// A file's schedule, or `text` itself when no such file exists.
Schedule load_schedule(const std::string& file_or_text);

// The schedule a sensor log commands: the Para-analyzer's state for each row
// of `time_s,s1..s6`, held until the next row (the last row for one frame
// period). Uses the spec's [evidence] and [para].
Schedule schedule_from_sensors(const std::string& path, const Spec& spec);

// The pulse width a segment commands under `spec` (angle through [angle],
// state through its [[state]]); throws InputError at the segment when the
// spec cannot say (a state it does not define).
Femtos commanded_width(const Segment& s, const Spec& spec);

}  // namespace servoscope

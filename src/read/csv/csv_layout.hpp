// Internal to the CSV reader: what a dialect's header says about the body.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "servoscope/base/decimal.hpp"
#include "servoscope/base/diagnostic.hpp"
#include "servoscope/base/time.hpp"

namespace servoscope::csv {

struct Channel {
  std::string name;
  std::size_t col = 0;
  double scale = 1.0;  // value × scale = volts (or logic level)
};

struct Layout {
  std::string dialect;
  char sep = ',';
  bool decimal_comma = false;
  bool digital = false;          // logic levels, one row per change (no interpolation)
  std::size_t first_data = 0;    // index into the head lines of the first data row
  // time: a column in units of `time_scale` seconds, or rebuilt as t0 + i·dt
  std::size_t time_col = 0;
  bool has_time_col = false;
  double time_scale = 1.0;
  bool uniform = false;
  Femtos t0 = 0, dt = 0;
  bool t0_from_first_row = false;  // uniform, with t0 from the first row's time column
  Femtos resolution = 0;           // the sample interval a header states (0: from the data)
  std::vector<Channel> channels;
};

// A line of the file split into fields (trimmed of spaces and quotes). The
// one splitter of header lines and logs; `starts`, when given, receives each
// field's offset in the line (for error columns). The data rows of a capture
// take the reader's own memchr loop instead (csv_reader.cpp), for speed.
void split_into(std::string_view line, char sep, std::vector<std::string_view>& fields,
                std::vector<std::size_t>* starts = nullptr);
std::vector<std::string_view> split(std::string_view line, char sep);
std::string_view trim(std::string_view s);
bool is_number(std::string_view s);
// Seconds per unit of a time column's name ("time_ms", "Time (us)", "t [s]";
// "time" and "t" alone are seconds); 0: not a time column; -1: a time
// column whose unit is not known ("Timestamp", "time_days").
double time_name_scale(std::string_view name);

struct HeadLine {
  std::string_view text;  // without the line end
  std::uint32_t line;
};

// Builds the layout of `dialect` from the first lines of the file; throws
// InputError (file:line) when the header is not what the dialect writes.
Layout parse_header(const std::string& dialect, const std::string& file, const std::vector<HeadLine>& head);

}  // namespace servoscope::csv

// Logs that travel beside a capture: six ultrasonic distances over time (the
// Para-analyzer's input) or the state in force over time. Plain CSV with a
// header row: `time_s,s1,…,s6` or `time_s,state`; `,` `;` or tab separated;
// blank lines and `#` comments skipped. Read in one streaming pass.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "servoscope/read/evidence.hpp"
#include "servoscope/base/time.hpp"

namespace servoscope {

class CsvLog {
 public:
  explicit CsvLog(const std::string& path);  // reads the header; throws InputError
  const std::vector<std::string>& columns() const { return columns_; }
  // The next data row's fields, or false at the end of the file.
  bool next(std::vector<std::string_view>& fields);
  std::uint32_t line() const { return line_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(std::size_t column, const std::string& message) const;

  // Field parsers that fail with the field's location.
  // A time in seconds, in picoseconds (0..kMaxLogSeconds).
  Tick time_of(std::string_view field, std::size_t column) const;
  static constexpr double kMaxLogSeconds = 40 * 86400;
  double number_of(std::string_view field, std::size_t column) const;

 private:
  bool read_line();
  std::string path_;
  std::ifstream in_;
  std::string text_;
  char sep_ = ',';
  std::uint32_t line_ = 0;
  std::vector<std::string> columns_;
  std::vector<std::size_t> starts_;  // column start offsets of the current line
};

// One row of a sensor log turned into evidence.
struct EvidenceRow {
  Tick time = 0;  // picoseconds
  int mu = 0, lambda = 0;  // per-mille
  std::uint32_t line = 0;
};

// Reads sensor distances and computes μ and λ with the spec's [evidence].
class SensorLog {
 public:
  SensorLog(const std::string& path, const EvidenceSpec& evidence);
  bool next(EvidenceRow& row);
  const std::string& path() const { return log_.path(); }

 private:
  CsvLog log_;
  const EvidenceSpec& ev_;
  std::size_t time_col_ = 0;
  std::vector<std::size_t> left_, right_;
  std::vector<std::string_view> fields_;
  Tick last_time_ = -1;
};

// A sensor log's (μ, λ) trajectory through the spec's [evidence], thinned to
// at most `max_points` (consecutive repeats dropped first).
std::vector<std::pair<int, int>> load_trajectory(const std::string& sensors, const EvidenceSpec& evidence,
                                                 std::size_t max_points = 5000);

}  // namespace servoscope

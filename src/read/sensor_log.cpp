#include "servoscope/read/sensor_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "csv/csv_layout.hpp"
#include "servoscope/base/diagnostic.hpp"
#include "servoscope/para/para.hpp"

namespace servoscope {
namespace {
constexpr std::size_t kMaxLogLine = 64u << 10;
}  // namespace
using csv::trim;

CsvLog::CsvLog(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw InputError({path, 0, 0}, "cannot open");
  if (!read_line()) throw InputError({path, 0, 0}, "empty file: expected a header row such as time_s,s1,…");
  if (text_.starts_with("\xEF\xBB\xBF")) text_.erase(0, 3);
  // the separator is whichever of , ; tab the header uses
  for (char c : {',', ';', '\t'})
    if (text_.find(c) != std::string::npos) {
      sep_ = c;
      break;
    }
  std::vector<std::string_view> f;
  csv::split_into(text_, sep_, f);
  columns_.assign(f.begin(), f.end());
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    const std::string& c = columns_[i];
    double d;
    auto r = std::from_chars(c.data(), c.data() + c.size(), d);
    if (!c.empty() && r.ec == std::errc() && r.ptr == c.data() + c.size())
      throw InputError({path, line_, 1}, "the first row must name the columns (e.g. time_s,s1,s2), not hold numbers");
  }
}

bool CsvLog::read_line() {
  // a bounded getline: a log row is short, a 2 GiB line is not a log
  while (true) {
    text_.clear();
    int c;
    while ((c = in_.get()) != std::char_traits<char>::eof() && c != '\n') {
      if (text_.size() >= kMaxLogLine)
        throw InputError({path_, line_ + 1, 0}, "a line longer than 64 KiB: not a sensor or state log");
      text_.push_back(static_cast<char>(c));
    }
    if (c == std::char_traits<char>::eof() && text_.empty()) break;
    ++line_;
    std::string_view t = trim(text_);
    if (t.empty() || t[0] == '#') continue;
    return true;
  }
  return false;
}

bool CsvLog::next(std::vector<std::string_view>& fields) {
  if (!read_line()) return false;
  csv::split_into(text_, sep_, fields, &starts_);
  if (fields.size() == columns_.size() + 1 && fields.back().empty()) fields.pop_back();  // trailing separator
  if (fields.size() != columns_.size())
    fail(fields.size(), fmt::format("{} fields where the header names {} columns", fields.size(), columns_.size()));
  return true;
}

void CsvLog::fail(std::size_t column, const std::string& message) const {
  std::uint32_t col = column < starts_.size() ? static_cast<std::uint32_t>(starts_[column] + 1) : 0;
  throw InputError({path_, line_, col}, message);
}

double CsvLog::number_of(std::string_view f, std::size_t column) const {
  double d = 0;
  if (!f.empty() && f[0] == '+') f.remove_prefix(1);
  auto r = std::from_chars(f.data(), f.data() + f.size(), d);
  if (f.empty() || r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(d))
    fail(column, fmt::format("'{}' in column {} is not a number", f, columns_[column]));
  return d;
}

Tick CsvLog::time_of(std::string_view f, std::size_t column) const {
  const double t = number_of(f, column);
  // 40 days: a month's soak and its log, in picoseconds well inside 64 bits
  if (t < 0 || t > kMaxLogSeconds)
    fail(column, fmt::format("time {} s is out of range (0..{} s, 40 days)", t, kMaxLogSeconds));
  return static_cast<Tick>(std::llround(t * 1e12));
}

SensorLog::SensorLog(const std::string& path, const EvidenceSpec& evidence) : log_(path), ev_(evidence) {
  const auto& cols = log_.columns();
  auto find = [&](const std::string& name) {
    auto it = std::find(cols.begin(), cols.end(), name);
    if (it == cols.end()) {
      std::string list;
      for (auto& c : cols) list += (list.empty() ? "" : ", ") + c;
      throw InputError({path, 1, 0}, fmt::format("no column '{}' (the spec's [evidence] names it); columns: {}", name, list));
    }
    return static_cast<std::size_t>(it - cols.begin());
  };
  if (ev_.left.empty()) {
    // default: time then six sensors, the first three on the left
    if (cols.size() != 7)
      throw InputError({path, 1, 0}, fmt::format("expected time and six sensor columns (left three, then right three), "
                                                 "found {} columns; or name them in the spec's [evidence]",
                                                 cols.size()));
    left_ = {1, 2, 3};
    right_ = {4, 5, 6};
  } else {
    for (auto& n : ev_.left) left_.push_back(find(n));
    for (auto& n : ev_.right) right_.push_back(find(n));
  }
}

bool SensorLog::next(EvidenceRow& row) {
  if (!log_.next(fields_)) return false;
  row.line = log_.line();
  row.time = log_.time_of(fields_[time_col_], time_col_);
  if (row.time < last_time_) log_.fail(time_col_, "time goes backwards");
  last_time_ = row.time;
  auto side = [&](const std::vector<std::size_t>& cols) {
    std::int64_t acc = ev_.mean ? 0 : INT64_MAX;
    for (auto c : cols) {
      const double d = log_.number_of(fields_[c], c);
      if (d < 0) log_.fail(c, fmt::format("negative distance {} in column {}", d, log_.columns()[c]));
      // beyond 10^9 units no sensor reads; the bound keeps the sum of six in 64 bits
      if (!(d <= 1e9))
        log_.fail(c, fmt::format("distance {} in column {} is beyond 10^9 {}", d,
                                 log_.columns()[c].empty() ? std::to_string(c + 1) : log_.columns()[c], ev_.unit));
      const std::int64_t milli = std::llround(d * 1000);
      acc = ev_.mean ? acc + milli : std::min(acc, milli);
    }
    if (ev_.mean) acc /= static_cast<std::int64_t>(cols.size());
    return pa_normalise(static_cast<int32_t>(std::min<std::int64_t>(acc, INT32_MAX)),
                        static_cast<int32_t>(ev_.min_range), static_cast<int32_t>(ev_.max_range));
  };
  const int free_left = side(left_), free_right = side(right_);
  row.mu = free_right;
  row.lambda = PA_PER_UNIT - free_left;
  return true;
}

std::vector<std::pair<int, int>> load_trajectory(const std::string& sensors, const EvidenceSpec& evidence, std::size_t max_points) {
  std::vector<std::pair<int, int>> all;
  SensorLog log(sensors, evidence);
  EvidenceRow row;
  while (log.next(row)) {
    if (!all.empty() && all.back() == std::make_pair(row.mu, row.lambda)) continue;
    all.emplace_back(row.mu, row.lambda);
    if (all.size() >= 4 * max_points) {  // thin as we go: every other point
      std::vector<std::pair<int, int>> half;
      for (std::size_t i = 0; i < all.size(); i += 2) half.push_back(all[i]);
      all = std::move(half);
    }
  }
  if (all.size() > max_points) {
    std::vector<std::pair<int, int>> thin;
    const double step = static_cast<double>(all.size()) / static_cast<double>(max_points);
    for (std::size_t i = 0; i < max_points; ++i) thin.push_back(all[static_cast<std::size_t>(static_cast<double>(i) * step)]);
    all = std::move(thin);
  }
  return all;
}

}  // namespace servoscope

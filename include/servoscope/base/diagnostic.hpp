// Errors and warnings about input, located GNU style: `file:line:col: error: …`.
// The library throws InputError for input it cannot accept (the CLI exits 2)
// and records warnings for oddities it can read past; it never prints.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_BASE
#include "servoscope/base/stage.hpp"
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace servoscope {

struct Location {
  std::string file;
  std::uint32_t line = 0;  // 0: the file as a whole
  std::uint32_t col = 0;   // 0: the line as a whole
};

std::string format_location(const Location& at);  // "f:12:3", "f:12" or "f"

class InputError : public std::runtime_error {
 public:
  InputError(Location at, const std::string& message);
  const Location& where() const { return at_; }
  const std::string& message() const { return message_; }

 private:
  Location at_;
  std::string message_;
};

// The read was stopped before the input ended (SIGINT or SIGTERM, or a
// watch's --duration): what was read so far can still be judged, and said
// to be only that (analysis.hpp: FileResult::cut).
class Interrupted : public std::runtime_error {
 public:
  Interrupted(std::string why, std::uint64_t bytes) : std::runtime_error(why), why_(std::move(why)), bytes_(bytes) {}
  const std::string& why() const { return why_; }
  std::uint64_t bytes() const { return bytes_; }

 private:
  std::string why_;
  std::uint64_t bytes_;
};

struct Warning {
  Location at;
  std::string message;
  std::string to_string() const;  // "f:12: warning: …"
};

// Warnings of one file, capped so that a file with a million oddities stays
// small in memory; the count of those dropped is kept.
class Warnings {
 public:
  static constexpr std::size_t kMax = 50;
  void add(Location at, std::string message);
  const std::vector<Warning>& list() const { return list_; }
  std::size_t dropped() const { return dropped_; }

 private:
  std::vector<Warning> list_;
  std::size_t dropped_ = 0;
};

}  // namespace servoscope

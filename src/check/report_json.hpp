// Internal to the diff: reading back the JSON `check` wrote, a pulse train's
// (diff.cpp) or a bus's (bus_diff.cpp). Anything that is not what check
// writes is an error of that file, said with its place.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "servoscope/base/time.hpp"

namespace servoscope::report_json {

using nlohmann::json;

// The document in `text` (a file's, named `path`); InputError at the line and
// column of a syntax error, or for a file no report of servoscope's could be.
json parse(const std::string& text, const std::string& path);
// The text of `path`; InputError when it cannot be read.
std::string read(const std::string& path);

// A JSON value as check writes it; anything else is the file's error.
class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}
  [[noreturn]] void fail(const std::string& msg) const;
  // o[key] in seconds as femtoseconds (nullopt when absent or null)
  std::optional<Femtos> seconds(const json& o, const char* key, const std::string& where) const;
  // o[key] as a count (0 when absent)
  std::uint64_t count(const json& o, const char* key, const std::string& where) const;
  const json& object(const json& o, const char* key, const std::string& where) const;

 private:
  std::string path_;
};

}  // namespace servoscope::report_json

// Internal to the spec reader: a scan of a spec's text before toml++ sees
// it. toml++ 3.3.0 (Debian 12) recurses once per nesting level (40 000
// levels overflow the stack) and reaches internal assertions — undefined
// behaviour in a release build — on a few malformed inputs (`[$`, `x=[}`, a
// lone non-ASCII byte outside a string; upstream #190, #294, #301). Each of
// those is refused here with its line and column, so the parser only ever
// sees text it handles. The scan knows strings and comments, nothing more.
#pragma once
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "servoscope/base/diagnostic.hpp"

namespace servoscope {

inline constexpr std::size_t kMaxSpecBytes = 1u << 20;  // a spec of a 1 MiB is no spec
inline constexpr std::size_t kMaxSpecDepth = 32;        // arrays, inline tables, dotted keys

inline void guard_toml(const std::string& path, std::string_view text) {
  if (text.size() > kMaxSpecBytes) throw InputError({path, 0, 0}, "a spec file larger than 1 MiB: not a spec");
  std::uint32_t line = 1, col = 0;
  auto fail = [&](const std::string& msg) { throw InputError({path, line, col}, msg); };
  std::vector<char> open;  // brackets open in values: '[' or '{'
  bool line_start = true;  // nothing but blanks yet on this line
  std::size_t dots = 0;    // dotted-key depth on this line
  auto bare = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    ++col;
    if (c == '\n') {
      ++line, col = 0, line_start = true, dots = 0;
      continue;
    }
    if (c == '#') {  // a comment: to the end of the line
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {  // a string, single- or multi-line
      const bool triple = text.substr(i, 3) == std::string_view(c == '"' ? "\"\"\"" : "'''");
      const std::string_view end = triple ? (c == '"' ? "\"\"\"" : "'''") : std::string_view(&text[i], 1);
      std::size_t j = i + (triple ? 3 : 1);
      for (; j < text.size(); ++j) {
        if (c == '"' && text[j] == '\\') {
          ++j;
          continue;
        }
        if (text[j] == '\n') {
          if (!triple) break;  // toml++ reports the unterminated string itself
          ++line, col = 0;
        }
        if (text.substr(j, end.size()) == end) break;
      }
      i = j + (j < text.size() && text[j] != '\n' ? end.size() - 1 : 0);
      if (j < text.size() && text[j] == '\n') --i;
      line_start = false;
      continue;
    }
    if (static_cast<unsigned char>(c) >= 0x80)
      fail("a non-ASCII character outside a string or comment (TOML allows it only in \"…\" and after #)");
    if (c == ' ' || c == '\t' || c == '\r') continue;
    if (line_start && c == '[' && open.empty()) {  // a table header: [name] or [[name]]
      std::size_t j = i + 1;
      if (j < text.size() && text[j] == '[') ++j;
      while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
      if (j >= text.size() || !(bare(text[j]) || text[j] == '"' || text[j] == '\''))
        fail("a table header needs a name after '[' (letters, digits, _ and -, or a quoted name)");
      line_start = false;
      continue;
    }
    line_start = false;
    if (c == '.' && open.empty() && ++dots > kMaxSpecDepth) fail("a key with more than 32 dotted parts");
    if (c == '[' || c == '{') {
      if (open.size() >= kMaxSpecDepth) fail("values nested more than 32 deep");
      open.push_back(c);
    } else if (c == ']' || c == '}') {
      if (open.empty()) continue;  // a table header's closing bracket, or toml++'s to report
      if ((c == ']') != (open.back() == '['))
        fail(std::string("'") + c + "' closes a '" + open.back() + "'");
      open.pop_back();
    }
  }
}

// A TOML file's text, at most 1 MiB; `what` names it in the errors ("spec").
inline std::string read_toml_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path, 0, 0}, std::string("cannot read ") + what + ": " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size > static_cast<std::streamoff>(kMaxSpecBytes))
    throw InputError({path, 0, 0}, std::string("a ") + what + " file larger than 1 MiB: not a " + what);
  in.seekg(0);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The text guarded, then parsed; toml++'s errors as file:line:col.
inline toml::table parse_toml(const std::string& text, const std::string& path, const char* what) {
  if (text.size() > kMaxSpecBytes)
    throw InputError({path, 0, 0}, std::string("a ") + what + " file larger than 1 MiB: not a " + what);
  guard_toml(path, text);
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    std::string d(e.description());
    if (b.line == 0) throw InputError({path, 0, 0}, std::string("cannot read ") + what + ": " + d);
    throw InputError({path, static_cast<std::uint32_t>(b.line), static_cast<std::uint32_t>(b.column)}, d);
  }
}

}  // namespace servoscope

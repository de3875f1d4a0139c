#include "text_match.hpp"

#include <map>
#include <mutex>
#include <regex>

namespace servoscope::test {
namespace {

// Each pattern compiled once per test program.
const std::regex& compiled(const std::string& re) {
  static std::mutex m;
  static std::map<std::string, std::regex> cache;
  std::lock_guard lock(m);
  auto it = cache.find(re);
  if (it == cache.end()) it = cache.emplace(re, std::regex(re)).first;
  return it->second;
}

std::vector<std::string> groups(const std::smatch& m) {
  std::vector<std::string> out;
  for (const auto& g : m) out.push_back(g.str());
  return out;
}

}  // namespace

bool search(const std::string& text, const std::string& re) { return std::regex_search(text, compiled(re)); }

std::vector<std::string> match(const std::string& text, const std::string& re) {
  std::smatch m;
  if (!std::regex_search(text, m, compiled(re))) return {};
  return groups(m);
}

std::vector<std::vector<std::string>> match_all(const std::string& text, const std::string& re) {
  std::vector<std::vector<std::string>> out;
  for (std::sregex_iterator it(text.begin(), text.end(), compiled(re)), end; it != end; ++it) out.push_back(groups(*it));
  return out;
}

std::string replace(const std::string& text, const std::string& re, const std::string& with) {
  return std::regex_replace(text, compiled(re), with);
}

}  // namespace servoscope::test

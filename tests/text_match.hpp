// Regular expressions for the tests, compiled in one place (text_match.cpp):
// every test file that instantiated <regex> itself took 10–35 s to compile
// in the sanitizer build, the slowest files of the suite.
#pragma once
#include <string>
#include <vector>

namespace servoscope::test {

// Whether `re` (ECMAScript) matches somewhere in `text`.
bool search(const std::string& text, const std::string& re);
// The first match's groups, group 0 the whole match; empty when none.
std::vector<std::string> match(const std::string& text, const std::string& re);
// Every match's groups, in order.
std::vector<std::vector<std::string>> match_all(const std::string& text, const std::string& re);
// Every match replaced by `with` ($1… for groups).
std::string replace(const std::string& text, const std::string& re, const std::string& with);

}  // namespace servoscope::test

#include <fmt/format.h>

#include "servoscope/report.hpp"

namespace servoscope {
namespace {

std::string xml(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') out += ' ';
        else out += c;
    }
  }
  return out;
}

constexpr std::size_t kFirst = 10;  // violations quoted in a failure

}  // namespace

void write_junit(std::ostream& out, const std::vector<FileOutcome>& outcomes, const Spec& spec) {
  std::size_t tests = 0, failures = 0, errors = 0;
  for (auto& o : outcomes) {
    if (!o.result) {
      ++tests;
      ++errors;
      continue;
    }
    for (std::size_t i = 0; i < kRuleCount; ++i) {
      ++tests;
      if (o.result->violations.count(static_cast<Rule>(i))) ++failures;
    }
  }
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format("<testsuites name=\"servoscope\" tests=\"{}\" failures=\"{}\" errors=\"{}\">\n", tests, failures,
                     errors);
  for (auto& o : outcomes) {
    if (!o.result) {
      out << fmt::format("  <testsuite name=\"{}\" tests=\"1\" failures=\"0\" errors=\"1\" skipped=\"0\">\n", xml(o.file));
      out << fmt::format("    <testcase classname=\"{}\" name=\"read\" file=\"{}\">\n", xml(o.file), xml(o.file));
      out << fmt::format("      <error type=\"input\" message=\"{}\"/>\n", xml(o.error));
      out << "    </testcase>\n  </testsuite>\n";
      continue;
    }
    const FileResult& r = *o.result;
    std::size_t f = 0, skipped = 0;
    for (std::size_t i = 0; i < kRuleCount; ++i) {
      if (!r.checked[i]) ++skipped;
      else if (r.violations.count(static_cast<Rule>(i))) ++f;
    }
    out << fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"{}\">\n",
                       xml(r.file), kRuleCount, f, skipped);
    out << fmt::format("    <properties><property name=\"spec\" value=\"{}\"/><property name=\"signal\" value=\"{}\"/>"
                       "<property name=\"pulses\" value=\"{}\"/></properties>\n",
                       xml(spec.path), xml(r.signal), r.pulses());
    for (std::size_t i = 0; i < kRuleCount; ++i) {
      const Rule rule = static_cast<Rule>(i);
      out << fmt::format("    <testcase classname=\"{}\" name=\"{}\" file=\"{}\"", xml(r.file), rule_name(rule),
                         xml(r.file));
      if (!r.checked[i]) {
        out << ">\n      <skipped message=\"rule not in the spec\"/>\n    </testcase>\n";
        continue;
      }
      const auto n = r.violations.count(rule);
      if (n == 0) {
        out << "/>\n";
        continue;
      }
      std::string body, first;
      std::size_t quoted = 0;
      for (auto& v : r.violations.kept()) {
        if (v.rule != rule) continue;
        std::string line = violation_line(r, v);
        if (first.empty()) first = line;
        if (quoted++ < kFirst) body += line + "\n";
      }
      if (n > quoted || quoted > kFirst) body += fmt::format("… {} {} violations in all\n", n, rule_name(rule));
      out << fmt::format(">\n      <failure type=\"{}\" message=\"{} violation{}; first: {}\">{}</failure>\n    </testcase>\n",
                         rule_name(rule), n, n == 1 ? "" : "s", xml(first), xml(body));
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
}

}  // namespace servoscope

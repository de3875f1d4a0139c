// servoscope(1) says what --help says: every subcommand --help lists has its
// section in the page, and each section names exactly the options that
// subcommand's --help prints (CLI11's formatter and the page's writer are
// separate code; what one prints, the other must too).
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "support.hpp"
#include "text_match.hpp"

using namespace servoscope::test;

namespace {

// The option names of a --help text: -x and --long at the start of a line.
std::set<std::string> help_options(const std::string& help) {
  std::set<std::string> out;
  std::istringstream in(help);
  for (std::string line; std::getline(in, line);) {
    const auto m = servoscope::test::match(line, R"(^\s+((?:-[A-Za-z0-9],)?--?[A-Za-z0-9][A-Za-z0-9-]*))");
    if (m.empty()) continue;
    std::string names = m[1];
    for (std::size_t c; (c = names.find(',')) != std::string::npos; names.erase(0, c + 1)) out.insert(names.substr(0, c));
    out.insert(names);
  }
  out.erase("-h");
  out.erase("--help");
  return out;
}

// The options a page section names on its .B lines, roff's \- undone.
std::set<std::string> page_options(const std::string& section) {
  std::set<std::string> out;
  std::istringstream in(section);
  for (std::string line; std::getline(in, line);) {
    if (!line.starts_with(".B \\-")) continue;
    line = servoscope::test::replace(line.substr(3), R"(\\-)", "-");
    line = line.substr(0, line.find(" \" \""));
    std::istringstream names(servoscope::test::replace(line, ",", " "));
    for (std::string n; names >> n;) out.insert(n);
  }
  return out;
}

}  // namespace

TEST(Manual, EveryOptionOfHelpIsInTheManPage) {
  auto top = run_servoscope("--help");
  ASSERT_EQ(top.status, 0);
  auto page = run_servoscope("manual --man");
  ASSERT_EQ(page.status, 0) << page.err;
  std::vector<std::string> subcommands;
  {
    std::istringstream in(top.out.substr(top.out.find("Subcommands:")));
    std::string line;
    std::getline(in, line);
    for (; std::getline(in, line);) {
      std::istringstream w(line);
      std::string name;
      if (w >> name) subcommands.push_back(name);
    }
  }
  ASSERT_GE(subcommands.size(), 9u) << top.out;
  for (const auto& sub : subcommands) {
    const std::string head = ".SS \"servoscope " + sub + " ";
    const auto at = page.out.find(head);
    ASSERT_NE(at, std::string::npos) << "servoscope(1) has no section for " << sub;
    const auto next = page.out.find("\n.S", at + 1);
    const std::string section = page.out.substr(at, next == std::string::npos ? std::string::npos : next - at);
    auto help = run_servoscope(sub + " --help");
    ASSERT_EQ(help.status, 0) << sub;
    const auto want = help_options(help.out);
    EXPECT_TRUE(!want.empty() || sub == "formats") << sub;  // formats takes none
    EXPECT_EQ(page_options(section), want) << "servoscope(1) and `servoscope " << sub << " --help` disagree";
  }
  for (const char* s : {".SH EXIT STATUS", ".SH FILES", ".SH EXAMPLES", ".SH SEE ALSO"})
    EXPECT_NE(page.out.find(s), std::string::npos) << s;
}

// The built page is the one `servoscope manual --man` prints now (the build
// writes it after each link of the binary).
TEST(Manual, TheBuiltPageIsCurrent) {
  const std::string built = binary().substr(0, binary().rfind('/')) + "/servoscope.1";
  auto page = run_servoscope("manual --man");
  EXPECT_EQ(read_file(built), page.out);
  auto bad = run_servoscope("manual");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--man or --bash-completion"), std::string::npos) << bad.err;
}

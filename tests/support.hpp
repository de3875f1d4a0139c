// Helpers shared by the tests: temporary files, running the binary, the
// shared real captures (absent in some checkouts: tests then skip).
#pragma once
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <sstream>
#include <string>

#include "servoscope/read/capture.hpp"
#include "text_match.hpp"

namespace servoscope::test {

// This test process's scratch directory, removed when the process ends —
// kept when a test failed, or when SERVOSCOPE_KEEP_TEST_TMP is set, so that
// what a failing test wrote can be looked at.
inline std::filesystem::path temp_dir() {
  struct Scratch {
    std::filesystem::path dir;
    Scratch() {
      std::string tmpl = (std::filesystem::temp_directory_path() / "servoscope-test-XXXXXX").string();
      if (!::mkdtemp(tmpl.data())) std::abort();
      dir = tmpl;
    }
    ~Scratch() {
      const bool failed = ::testing::UnitTest::GetInstance()->Failed();
      if (failed || std::getenv("SERVOSCOPE_KEEP_TEST_TMP")) {
        std::fprintf(stderr, "test files kept in %s\n", dir.c_str());
        return;
      }
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const Scratch scratch;
  return scratch.dir;
}

// The servoscope binary under test. A suite's objects are compiled once, in
// the plain build, and the sanitizer build of scripts/test links the same
// objects against its own library: there ctest sets SERVOSCOPE_BINARY to
// that tree's sanitized binary (tests/CMakeLists.txt), which the compiled-in
// path would miss.
inline const std::string& binary() {
  static const std::string path = [] {
    const char* env = std::getenv("SERVOSCOPE_BINARY");
    return std::string(env && *env ? env : SERVOSCOPE_BINARY);
  }();
  return path;
}

inline std::string write_file(const std::string& name, const std::string& content) {
  auto p = temp_dir() / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ../shared/real-captures beside the checkout, or "" when it is absent.
inline std::string real_captures() {
  std::filesystem::path p = std::filesystem::path(SERVOSCOPE_SOURCE_DIR) / ".." / "shared" / "real-captures";
  return std::filesystem::is_directory(p) ? p.lexically_normal().string() : std::string();
}

inline std::string source_path(const std::string& rel) {
  return (std::filesystem::path(SERVOSCOPE_SOURCE_DIR) / rel).string();
}

struct RunResult {
  int status = -1;
  std::string out, err;
};

// With SERVOSCOPE_JSON_SINK=DIR (scripts/test sets it), the JSON every
// `--json -` run prints is kept there as SUBCOMMAND-PID-N.json, so that all
// the JSON the suite makes is held to docs/schema/ afterwards.
inline void keep_json(const std::string& args, const RunResult& r) {
  const char* sink = std::getenv("SERVOSCOPE_JSON_SINK");
  if (!sink || r.status == 2 || args.find("--json -") == std::string::npos || r.out.empty() || (r.out[0] != '{' && r.out[0] != '['))
    return;
  static int n = 0;
  const std::string sub = args.substr(0, args.find(' '));
  std::ofstream(std::filesystem::path(sink) / (sub + "-" + std::to_string(::getpid()) + "-" + std::to_string(++n) + ".json"),
                std::ios::binary)
      << r.out;
}

// Runs the servoscope binary with `args` (a shell word list) in `cwd`, its
// standard input `input` (a file; /dev/null by default; "" leaves it to
// `args`, which may pipe into it), in an environment without GITHUB_ACTIONS
// (which turns annotations on; a CI job on GitHub sets it) plus `env`
// (VAR=value words).
inline RunResult run_servoscope(const std::string& args, const std::string& cwd = SERVOSCOPE_SOURCE_DIR,
                                const std::string& input = "/dev/null", const std::string& env = "") {
  static int n = 0;
  auto out = temp_dir() / ("run" + std::to_string(++n) + ".out");
  auto err = temp_dir() / ("run" + std::to_string(n) + ".err");
  std::string cmd = "cd '" + cwd + "' && env -u GITHUB_ACTIONS " + env + " '" + binary() + "' " + args + " >'" +
                    out.string() + "' 2>'" + err.string() + "'" + (input.empty() ? std::string() : " <'" + input + "'");
  int rc = std::system(cmd.c_str());
  RunResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_file(out.string());
  r.err = read_file(err.string());
  keep_json(args, r);
  return r;
}

// A run's own time and clock, which JUnit records, as placeholders.
inline std::string without_clock(const std::string& xml) {
  return replace(replace(xml, R"( time="[0-9]+\.[0-9]+")", " time=\"T\""), R"( timestamp="[0-9T:-]+")",
                 " timestamp=\"STAMP\"");
}

// A report against tests/golden/NAME (JUnit's clock blanked); with
// SERVOSCOPE_UPDATE_GOLDEN set, the report becomes the golden file.
inline void golden(const std::string& name, const std::string& raw) {
  namespace fs = std::filesystem;
  const std::string actual = name.ends_with(".xml") ? without_clock(raw) : raw;
  const std::string path = source_path("tests/golden/" + name);
  if (std::getenv("SERVOSCOPE_UPDATE_GOLDEN")) {
    write_file("golden-tmp", actual);
    fs::copy_file(temp_dir() / "golden-tmp", path, fs::copy_options::overwrite_existing);
    return;
  }
  ASSERT_TRUE(fs::exists(path)) << "missing golden file " << path << " (run with SERVOSCOPE_UPDATE_GOLDEN=1)";
  EXPECT_EQ(actual, read_file(path)) << "report differs from " << path;
}

}  // namespace servoscope::test

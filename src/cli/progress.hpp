// The progress line for long reads: on standard error, only when it is a
// terminal, only once a file has taken about a second, never with --quiet
// or in CI (CI, GITHUB_ACTIONS, GITLAB_CI set), and erased when the work is
// done, so nothing of it is left in a log or a pipe.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "servoscope/read/byte_source.hpp"

namespace servoscope::cli {

class TerminalProgress final : public ReadProgress {
 public:
  // `files`: what will be read (their sizes give the total; "-" counts as unknown).
  explicit TerminalProgress(const std::vector<std::string>& files);
  ~TerminalProgress() override;  // erases the line
  void on_read(std::size_t bytes) override;

  // A progress line, or nullptr when none is wanted.
  static std::unique_ptr<TerminalProgress> make(const std::vector<std::string>& files, bool quiet);

 private:
  void draw(std::chrono::steady_clock::time_point now);
  std::uint64_t total_ = 0;  // 0: unknown (standard input)
  std::atomic<std::uint64_t> done_{0};
  std::chrono::steady_clock::time_point start_, last_;
  std::chrono::duration<double> after_{1.0};
  std::mutex m_;
  bool shown_ = false;
};

}  // namespace servoscope::cli

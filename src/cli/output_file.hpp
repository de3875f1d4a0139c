// An output the CLI writes only when the run has succeeded: a temporary file
// beside the target, renamed into place on commit and removed otherwise, so
// no report is ever left half-written. "-" is standard output (buffered in a
// temporary file until commit). A device or FIFO (/dev/null) is written in
// place, never replaced; a symbolic link's target is. Opening early makes a
// bad path fail before any work is done.
#pragma once
#include <cstdio>
#include <string>

namespace servoscope::cli {

class OutputFile {
 public:
  OutputFile() = default;
  explicit OutputFile(std::string path);  // throws std::runtime_error
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  OutputFile(OutputFile&& o) noexcept;
  OutputFile& operator=(OutputFile&& o) noexcept;
  ~OutputFile();

  bool is_open() const { return f_ != nullptr; }
  bool is_stdout() const { return path_ == "-"; }
  std::FILE* stream() { return f_; }
  void write(const std::string& s);
  void commit();  // throws std::runtime_error

 private:
  void discard();
  std::string path_, target_, tmp_;  // target_: the file renamed onto (a symlink's target)
  std::FILE* f_ = nullptr;
  bool direct_ = false;  // a device or FIFO: written in place, nothing renamed
};

// The directory a plot (or a family of plots named after it) goes into must
// exist and be writable; throws std::runtime_error "PATH: error: …".
void check_plot_directory(const std::string& plot_path);

}  // namespace servoscope::cli

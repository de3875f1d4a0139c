// Where a capture's bytes come from: a file read in fixed-size chunks, or
// bytes already in memory (a fuzzer's input, a test) handed out in chunks
// of chosen sizes, so that every reader sees the chunk boundaries a pipe
// would give it.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace servoscope {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // The next bytes, valid until the next call; empty at the end of input.
  virtual std::string_view next() = 0;
  // How many bytes it has given so far (0 when it does not count).
  virtual std::uint64_t given() const { return 0; }
};

// Told of every chunk as a file is read (the command line's progress line on
// a terminal): the library counts, it never prints.
class ReadProgress {
 public:
  virtual ~ReadProgress() = default;
  virtual void on_read(std::size_t bytes) = 0;  // called from the thread reading the file
};

// Opens `file` for reading in 1 MiB chunks ("-": standard input, read as it
// arrives); throws InputError when it cannot.
std::unique_ptr<ByteSource> open_file_source(const std::string& file);

// The flag every file read checks between chunks and when a blocking read is
// interrupted: once set (by the command line's SIGINT handler), the read
// throws Interrupted with the bytes read so far. The library never sets it.
void set_stop_flag(const std::atomic<int>* flag);
// Why a set flag stopped a read: "SIGINT", "SIGTERM" (the flag's value is the signal number).
std::string stop_reason(int value);
// Throws Interrupted (with `bytes` read) when the stop flag is set: for the
// readers that do not read through a ByteSource (the pieces driver).
void check_read_stop(std::uint64_t bytes);

// A stream with no end (servoscope watch): standard input, a FIFO, or a
// file that another program is still appending to (`follow`, as tail -f).
// next() waits for data at most `tick` at a time and calls `on_tick` at
// least that often (a status line), ends at the end of input (not, with
// `follow`, at a regular file's end), and throws Interrupted when the stop
// flag is set or `duration` of wall-clock time has passed.
struct LiveOptions {
  bool follow = false;
  double duration_s = 0;       // 0: no limit
  double tick_s = 0.25;
  std::function<void()> on_tick;
};
std::unique_ptr<ByteSource> open_live_source(const std::string& file, LiveOptions options);

// Hands out `bytes` (not copied: it must outlive the source) in chunks whose
// sizes `chunk_size` chooses (called once per chunk, a result of 0 taken as 1);
// no function: one chunk.
class MemorySource : public ByteSource {
 public:
  explicit MemorySource(std::string_view bytes, std::function<std::size_t()> chunk_size = {})
      : bytes_(bytes), chunk_size_(std::move(chunk_size)) {}
  std::string_view next() override;

 private:
  std::string_view bytes_;
  std::function<std::size_t()> chunk_size_;
};

}  // namespace servoscope

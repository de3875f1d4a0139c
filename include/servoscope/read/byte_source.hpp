// Where a capture's bytes come from: a file read in fixed-size chunks, or
// bytes already in memory (a fuzzer's input, a test) handed out in chunks
// of chosen sizes, so that every reader sees the chunk boundaries a pipe
// would give it.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <cstddef>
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

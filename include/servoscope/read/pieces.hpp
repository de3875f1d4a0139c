// Reading one big file on several threads. The body of a VCD (from a `#time`
// line) and of a scope CSV on its fast path (from a row) is cut into pieces
// at such lines; each piece is parsed on a worker thread from an assumed
// state at its start, and the pieces are then replayed in file order on the
// reading thread, which checks each assumption against the true state of the
// one-pass reader and parses the piece itself where it does not hold. What
// the sink sees — every value, line number, doubt and error — is therefore
// exactly what the one-thread read gives (the `Pieces` tests compare them on
// random cuts).
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_READ
#include "servoscope/base/stage.hpp"
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>

namespace servoscope {

class Reader;
class ReadProgress;

// What a read in pieces did (tests, and the honest figure of how much of a
// file the threads really parsed).
struct PieceStats {
  std::uint64_t pieces = 0;         // replayed in order
  std::uint64_t worker_bytes = 0;   // of them, taken as the workers parsed them
  std::uint64_t one_pass_bytes = 0; // read by the one-pass reader (the head, fallbacks, the rest)
};

// How a file is read in pieces. One job, or a file shorter than `min_bytes`
// (or a pipe: only a seekable file is cut), reads in one pass as before.
struct PieceOptions {
  unsigned jobs = 1;                       // worker threads; 0 = all cores
  std::uint64_t min_bytes = 32ull << 20;   // smaller files: one pass (the threads would cost more than they give)
  std::size_t piece_bytes = 256u << 10;    // a piece's nominal size: read and parsed while in the cache
  PieceStats* stats = nullptr;             // told what was done
};

// What a worker made of one piece; only its reader knows what is inside.
class ParsedPiece {
 public:
  virtual ~ParsedPiece() = default;
};

// A reader whose body can be cut into pieces.
class Splittable {
 public:
  virtual ~Splittable() = default;
  // Whether the bytes fed from here on may be cut: the header is read, no
  // partial line is held, and the body is in a state a piece can assume.
  virtual bool can_split() const = 0;
  // Whether a piece may begin at `line`, the start of a line (its first
  // bytes up to `end`).
  virtual bool starts_piece(const char* line, const char* end) const = 0;
  // Parses a piece on any thread (the reader is not changed: thread-safe)
  // into `out`: null, or an earlier piece's result whose buffers it reuses
  // (fresh memory per piece costs a page fault per 4 KiB).
  virtual void parse(std::string_view piece, std::unique_ptr<ParsedPiece>& out) const = 0;
  // On the reading thread, in file order: delivers what parse() found, or
  // feeds `piece` through the one-pass reader where its assumption failed.
  // Returns how many of the piece's bytes were taken from parse() (the
  // rest went through the one-pass reader).
  virtual std::size_t replay(ParsedPiece& parsed, std::string_view piece) = 0;
};

// Where the bytes come from: a file by pread, or memory (tests).
class RandomAccess {
 public:
  virtual ~RandomAccess() = default;
  virtual std::uint64_t size() const = 0;
  // Reads up to `n` bytes at `offset`; fewer only at the end.
  virtual std::size_t read_at(char* to, std::size_t n, std::uint64_t offset) const = 0;
};

// Bytes already in memory (a fuzzer's input, a test), not copied: they must
// outlive it.
class MemoryAccess final : public RandomAccess {
 public:
  explicit MemoryAccess(std::string_view bytes) : bytes_(bytes) {}
  std::uint64_t size() const override { return bytes_.size(); }
  std::size_t read_at(char* to, std::size_t n, std::uint64_t offset) const override;

 private:
  std::string_view bytes_;
};

// Feeds `reader` the bytes of `input` from `from` to the end and finishes it:
// in pieces on `options.jobs` threads once its Splittable says it can be
// cut, else in one pass. Line-aligned while it waits for that. Rethrows the
// first error in file order.
void read_in_pieces(const RandomAccess& input, std::uint64_t from, Reader& reader, const PieceOptions& options,
                    ReadProgress* progress = nullptr);

}  // namespace servoscope

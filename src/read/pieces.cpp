// The pieces driver: worker threads load and parse pieces; the calling
// thread replays them in file order. At most jobs + 2 pieces are held at
// once, so memory is bounded by the piece size, not by the file's.
#include "servoscope/read/pieces.hpp"

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "servoscope/read/byte_source.hpp"
#include "servoscope/read/capture.hpp"

namespace servoscope {
namespace {

constexpr std::size_t kBlock = 1u << 20;

// Bytes that are not zeroed before they are read into (a vector's resize
// would write every byte once more).
struct Buffer {
  std::unique_ptr<char[]> data;
  std::size_t cap = 0, len = 0;
  void reserve(std::size_t n) {
    if (n <= cap) return;
    auto more = std::make_unique_for_overwrite<char[]>(n);
    if (len) std::memcpy(more.get(), data.get(), len);
    data = std::move(more);
    cap = n;
  }
};

// The bytes of a file range in a growable buffer: [base, base + len).
// pread into a buffer of about a piece, which the parse then finds in the
// cache: on the 419 MB benchmark VCD on 2 threads this took 259 ms where
// parsing a mapping of the file took 377 ms (a page fault per 4 KiB, and
// the bytes cold), and 8 MiB pieces 466 ms. 256 KiB pieces (the default)
// were 3–4 % faster than 512 KiB on the benchmark VCD and scope CSV: fewer
// fresh pages to fault in at the start, and a finer share between threads.
class Window {
 public:
  Window(const RandomAccess& in, Buffer& buf) : in_(in), buf_(buf) {}

  void start(std::uint64_t base, std::size_t want) {
    base_ = base;
    buf_.len = 0;
    // once: a slot's buffer is reused from piece to piece. No more than the
    // file holds from `base`: a small file takes a small buffer (under ASan
    // each MiB taken and freed is a MiB of shadow written: the suite's fuzz
    // replays spent half their time there)
    buf_.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(want + 2 * kBlock, in_.size() - base)));
    grow(want);
  }
  std::uint64_t end() const { return base_ + buf_.len; }
  // Makes the window reach at least `offset` (or the file's end); false at the end.
  bool reach(std::uint64_t offset) {
    while (end() < offset && end() < in_.size())
      grow(std::max<std::size_t>(std::max<std::size_t>(64u << 10, buf_.len / 4), static_cast<std::size_t>(offset - end())));
    return end() >= offset;
  }
  const char* at(std::uint64_t offset) const { return buf_.data.get() + (offset - base_); }
  std::string_view view(std::uint64_t from, std::uint64_t to) const {
    return {at(from), static_cast<std::size_t>(to - from)};
  }

 private:
  void grow(std::size_t n) {
    const std::uint64_t left = in_.size() > end() ? in_.size() - end() : 0;  // never past the file's end
    n = static_cast<std::size_t>(std::min<std::uint64_t>(n, left));
    if (n == 0) return;
    if (buf_.len + n > buf_.cap)
      buf_.reserve(std::max(buf_.len + n, static_cast<std::size_t>(std::min<std::uint64_t>(
                                              buf_.cap + buf_.cap / 2, in_.size() - base_))));
    buf_.len += in_.read_at(buf_.data.get() + buf_.len, n, base_ + buf_.len);
  }
  const RandomAccess& in_;
  Buffer& buf_;
  std::uint64_t base_ = 0;
};

// The first offset in [x, limit) at which a piece may start, or `limit`
// (the file's end is a boundary too); the window covers x - 1 onwards.
std::uint64_t boundary(Window& w, const Splittable& s, std::uint64_t x, std::uint64_t limit) {
  while (x < limit) {
    if (x > 0 && !w.reach(x)) return limit;
    if (x == 0 || *w.at(x - 1) == '\n') {
      w.reach(std::min(limit, x + 64));  // a few bytes of the line to judge it by
      if (w.end() > x && s.starts_piece(w.at(x), w.at(std::min(w.end(), x + 64)))) return x;
    }
    // the next line start
    while (true) {
      if (x >= limit || !w.reach(x + 1)) return limit;
      const std::size_t n = static_cast<std::size_t>(std::min(w.end(), limit) - x);
      const void* nl = std::memchr(w.at(x), '\n', n);
      if (nl) {
        x += static_cast<std::uint64_t>(static_cast<const char*>(nl) - w.at(x)) + 1;
        break;
      }
      x += n;
    }
  }
  return limit;
}

struct Slot {
  Buffer buf;
  std::string_view piece;
  std::unique_ptr<ParsedPiece> parsed;
  std::exception_ptr error;
  bool ready = false;
  bool too_long = false;  // no boundary near its end: read on in one pass from `begin`
  std::uint64_t begin = 0;
};

class Pool {
 public:
  Pool(const RandomAccess& in, Splittable& s, std::uint64_t from, std::size_t piece_bytes, unsigned jobs,
       PieceStats& stats)
      : in_(in), s_(s), stats_(stats), from_(from), step_(std::max<std::size_t>(1, piece_bytes)), size_(in.size()),
        count_((size_ - from + step_ - 1) / step_), ring_(jobs + 2) {
    // the calling thread is one of the jobs: it parses too while it waits
    for (unsigned j = 1; j < jobs; ++j) threads_.emplace_back([this] { work(); });
  }
  ~Pool() {
    {
      std::lock_guard lock(m_);
      stop_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  // Replays the pieces in order on this thread; returns where the rest of
  // the file must be read in one pass (the file's size when nothing is left).
  std::uint64_t replay_all(ReadProgress* progress) {
    for (std::uint64_t k = 0; k < count_; ++k) {
      check_read_stop(from_ + k * step_);  // Ctrl-C: the pieces so far are what was read
      Slot& slot = ring_[k % ring_.size()];
      {
        std::unique_lock lock(m_);
        while (!slot.ready) {
          if (next_ < count_ && next_ < replayed_ + ring_.size()) {
            const std::uint64_t mine = next_++;
            lock.unlock();
            make(mine);
            lock.lock();
          } else {
            cv_.wait(lock);
          }
        }
      }
      if (slot.error) std::rethrow_exception(slot.error);
      if (slot.too_long) return slot.begin;
      if (!slot.piece.empty()) {
        const std::size_t taken = s_.replay(*slot.parsed, slot.piece);
        ++stats_.pieces;
        stats_.worker_bytes += taken;
        stats_.one_pass_bytes += slot.piece.size() - taken;
      }
      if (progress) progress->on_read(static_cast<std::size_t>(std::min<std::uint64_t>(step_, size_ - from_ - k * step_)));
      slot.piece = {};  // (the parsed piece stays: its buffers serve the next)
      {
        std::lock_guard lock(m_);
        slot.ready = false;
        ++replayed_;
      }
      cv_.notify_all();
    }
    return size_;
  }

 private:
  void work() {
    while (true) {
      std::uint64_t k;
      {
        std::unique_lock lock(m_);
        cv_.wait(lock, [&] { return stop_ || next_ >= count_ || next_ < replayed_ + ring_.size(); });
        if (stop_ || next_ >= count_) return;
        k = next_++;
      }
      make(k);
    }
  }

  // Loads and parses piece k into its slot (any thread).
  void make(std::uint64_t k) {
    Slot& slot = ring_[k % ring_.size()];
    try {
      load(k, slot);
      if (!slot.piece.empty()) s_.parse(slot.piece, slot.parsed);
    } catch (...) {
      slot.error = std::current_exception();
    }
    {
      std::lock_guard lock(m_);
      slot.ready = true;
    }
    cv_.notify_all();
  }

  // Piece k: from the first boundary at or after its nominal start to the
  // first at or after the next piece's (the first piece starts at from_, a
  // boundary). Neighbours find the same boundary between them. A piece
  // whose end is not found within four steps of its nominal end (a VCD
  // with no time stamp for that long) would hold unbounded memory: the
  // pieces stop there and the rest is read in one pass.
  void load(std::uint64_t k, Slot& slot) {
    const std::uint64_t lo = from_ + k * step_;
    const std::uint64_t hi = std::min(size_, lo + step_);
    Window w(in_, slot.buf);
    const std::uint64_t base = lo > 0 ? lo - 1 : 0;
    // a line or two past the end, where the next boundary usually is
    w.start(base, static_cast<std::size_t>(std::min<std::uint64_t>(size_ - base, hi - base + 4096)));
    const std::uint64_t begin = k == 0 ? from_ : boundary(w, s_, lo, hi);
    if (begin >= hi) return;  // no boundary inside: the piece before runs through
    const std::uint64_t limit = std::min(size_, hi + 4 * static_cast<std::uint64_t>(step_) + 1);
    const std::uint64_t end = hi == size_ ? size_ : boundary(w, s_, hi, limit);
    if (end == limit && limit < size_) {
      slot.too_long = true;
      slot.begin = begin;
      return;
    }
    w.reach(end);
    slot.piece = w.view(begin, end);
  }

  const RandomAccess& in_;
  Splittable& s_;
  PieceStats& stats_;
  const std::uint64_t from_;
  const std::size_t step_;
  const std::uint64_t size_;
  const std::uint64_t count_;
  std::vector<Slot> ring_;
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t next_ = 0, replayed_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;  // last: started once the rest is built
};

}  // namespace

std::size_t MemoryAccess::read_at(char* to, std::size_t n, std::uint64_t offset) const {
  if (offset >= bytes_.size()) return 0;
  n = std::min<std::size_t>(n, bytes_.size() - offset);
  std::memcpy(to, bytes_.data() + offset, n);
  return n;
}

void read_in_pieces(const RandomAccess& input, std::uint64_t from, Reader& reader, const PieceOptions& options,
                    ReadProgress* progress) {
  Splittable* s = reader.splittable();
  const unsigned jobs = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  const std::uint64_t size = input.size();
  bool may_split = s && jobs > 1 && size >= options.min_bytes;
  PieceStats unused;
  PieceStats& stats = options.stats ? *options.stats : unused;
  Buffer block;
  // the one-pass reads: blocks no larger than a piece, so that a small file
  // cut into small pieces (the tests) is cut right after its header
  const std::size_t block_bytes = std::clamp<std::size_t>(options.piece_bytes, 64, kBlock);
  // While the reader may yet be cut, the reads start small and double, so
  // that the pieces start once the header is read: 16 KiB of a scope CSV,
  // where a whole block (256 KiB, about 2 ms) had been read on one thread first.
  // Their buffer is taken once, with the window's room: fresh pages cost a
  // fault each.
  std::size_t want = may_split ? std::min<std::size_t>(block_bytes, 16u << 10) : block_bytes;
  if (may_split) block.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(block_bytes + 2 * kBlock, size)));
  std::uint64_t pos = from;
  while (pos < size) {
    check_read_stop(pos);
    if (may_split && s->can_split()) {
      Window w(input, block);
      w.start(pos > 0 ? pos - 1 : 0, want);
      const std::uint64_t limit = std::min(size, w.end());
      const std::uint64_t b = boundary(w, *s, pos, limit);
      if (b == pos) {
        Pool pool(input, *s, pos, options.piece_bytes, jobs, stats);
        pos = pool.replay_all(progress);
        may_split = false;  // all done, or the rest in one pass
        want = block_bytes;
        continue;
      }
      // up to the boundary in one pass (the rest of a $comment, say)
      reader.feed(w.view(pos, b));
      stats.one_pass_bytes += b - pos;
      if (progress) progress->on_read(static_cast<std::size_t>(b - pos));
      pos = b;
      if (reader.done()) return;
      continue;
    }
    const std::size_t ask = static_cast<std::size_t>(std::min<std::uint64_t>(want, size - pos));
    block.reserve(ask);
    const std::size_t got = input.read_at(block.data.get(), ask, pos);
    want = std::min(block_bytes, 2 * want);
    const char* bytes = block.data.get();
    if (got == 0) break;
    std::size_t n = got;
    // whole lines while the reader may yet become splittable, so that it
    // holds no partial line when it does
    if (may_split && pos + got < size) {
      const void* nl = memrchr(bytes, '\n', got);
      if (nl) n = static_cast<std::size_t>(static_cast<const char*>(nl) - bytes) + 1;
    }
    reader.feed(std::string_view(bytes, n));
    stats.one_pass_bytes += n;
    if (progress) progress->on_read(n);
    pos += n;
    if (reader.done()) return;
  }
  reader.finish();
}

}  // namespace servoscope

// The streaming VCD reader (IEEE 1364 §18, with the dialects simavr,
// libsigrok and Icarus write). About 530 lines in one file on purpose: the
// header's declarations and the body's value changes share one identifier
// table and one state machine, and the hot body loop (fast_body) must see
// them inline to reach ~1 GB/s; split across files, the state would have to
// move into a header that only this file reads.
#include "servoscope/read/vcd_reader.hpp"

#include <fmt/format.h>

#include <array>
#include <bit>
#include <charconv>
#include <cstring>
#include <optional>
#include <string_view>
#include <unordered_map>

#include "servoscope/read/pieces.hpp"

namespace servoscope {
namespace {

// Bit characters: 0 invalid, else 1 + (0 | 1 | 2 = unknown). l/h are weak 0/1.
constexpr std::array<std::uint8_t, 256> make_bit_table() {
  std::array<std::uint8_t, 256> t{};
  t['0'] = 1; t['l'] = 1; t['L'] = 1;
  t['1'] = 2; t['h'] = 2; t['H'] = 2;
  for (unsigned char c : std::string_view("xXzZuUwW-")) t[c] = 3;
  return t;
}
constexpr auto kBit = make_bit_table();

constexpr std::size_t kMaxVcdLine = 16u << 20;  // longer lines are not a VCD (a 16 Mi-bit vector fits)
constexpr std::size_t kMaxVars = 1u << 20;   // declarations: 1 Mi, about 250 MB of header at most
constexpr std::size_t kMaxName = 4096;       // an identifier code or a name
constexpr std::size_t kMaxWords = 256;       // of one declaration: a name with spaces, a range

struct StringHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};

// The value of bit `bit` (or of the whole vector when bit < 0) in a VCD bit
// string, left-extended with 0, or with x/z when the string starts with one.
Value decode_bits(const char* b, const char* e, int bit) {
  const std::size_t n = static_cast<std::size_t>(e - b);
  if (bit >= 0) {
    char c = static_cast<std::size_t>(bit) < n ? b[n - 1 - static_cast<std::size_t>(bit)]
                                               : (kBit[static_cast<unsigned char>(*b)] == 3 ? *b : '0');
    std::uint8_t k = kBit[static_cast<unsigned char>(c)];
    return {k == 2 ? 1u : 0u, k != 3};
  }
  Value v{0, true};
  const char* from = n > 64 ? e - 64 : b;
  for (const char* p = from; p < e; ++p) {
    std::uint8_t k = kBit[static_cast<unsigned char>(*p)];
    v.bits = (v.bits << 1) | (k == 2 ? 1u : 0u);
    if (k == 3) v.known = false;
  }
  return v;
}

// Where the body's scan stands between tokens.
enum class Body : std::uint8_t { normal, comment, vector_id, real_id };

using IdMap = std::unordered_map<std::string, std::int32_t, StringHash, std::equal_to<>>;

// A piece of the body as a worker thread read it: the value changes it
// found, with lines counted from the piece's first, and the state it ended in.
struct VcdEvent {
  Tick t;
  std::uint64_t bits;
  std::uint32_t probe, line;
  bool known;
};
class VcdPiece final : public ParsedPiece, public CaptureSink {
 public:
  std::vector<Probe> on_header(const CaptureHeader&) override { return {}; }
  void on_value(std::size_t probe, Tick t, Value v, std::uint32_t line) override {
    events.push_back({t, v.bits, static_cast<std::uint32_t>(probe), line, v.known});
  }
  void on_start(Tick) override { odd = true; }
  void reset() {  // for the next piece, keeping the buffer
    events.clear();
    error.reset();
    warnings = {};
    odd = false;
  }
  void on_end(Tick, Tick) override { odd = true; }

  std::vector<VcdEvent> events;
  std::optional<InputError> error;
  Body body = Body::normal;
  std::string_view section;  // a literal's view
  std::string pending, tail;
  Tick time = 0;
  std::uint32_t lines = 1;
  Warnings warnings;
  bool odd = false;  // it did what a piece cannot (told a start): the piece is read again in one pass
};

class VcdReader final : public Reader, public Splittable {
 public:
  VcdReader(std::string file, CaptureSink& sink, Warnings& warnings)
      : file_(std::move(file)), sink_(&sink), warnings_(&warnings) {
    header_.format = "vcd";
    id1_.fill(-1);
  }
  VcdReader(const VcdReader&) = delete;
  VcdReader& operator=(const VcdReader&) = delete;

  Splittable* splittable() override { return this; }

  // ---- pieces (read/pieces.hpp) ----------------------------------------------
  // A piece starts at a `#time` line: the time is then its own, and a piece
  // assumes nothing else open (no $comment, section or half-read change).
  bool can_split() const override {
    return mode_ == Mode::body && body_ == Body::normal && section_.empty() && tail_.empty() && have_time_ && !done_;
  }
  bool starts_piece(const char* line, const char* end) const override { return line < end && *line == '#'; }

  void parse(std::string_view piece, std::unique_ptr<ParsedPiece>& parsed) const override {
    if (!parsed) parsed = std::make_unique<VcdPiece>();
    auto* out = static_cast<VcdPiece*>(parsed.get());
    out->reset();
    VcdReader r(*this, *out, out->warnings);
    try {
      r.feed(piece);
    } catch (const InputError& e) {
      out->error = e;
    }
    out->body = r.body_;
    if (r.body_ == Body::real_id) out->odd = true;  // a real's value without its id yet: read in one pass
    out->section = r.section_;
    out->pending = std::move(r.pending_value_);
    out->time = r.time_;
    out->lines = r.line_;
    out->tail = std::move(r.tail_);
  }

  std::size_t replay(ParsedPiece& parsed, std::string_view piece) override {
    auto& p = static_cast<VcdPiece&>(parsed);
    // the piece assumed a body with nothing open and a first time stamp no
    // earlier than the last: else the one-pass reader reads it (and says
    // what is wrong, where)
    std::uint64_t first = 0;
    const char* e = piece.data() + piece.size();
    const auto r = piece.size() > 1 ? std::from_chars(piece.data() + 1, e, first) : std::from_chars_result{e, std::errc::invalid_argument};
    if (!can_split() || p.odd || !p.warnings.list().empty() || r.ec != std::errc() ||
        first > static_cast<std::uint64_t>(INT64_MAX) || static_cast<Tick>(first) < time_) {
      feed(piece);
      return 0;
    }
    const std::uint32_t base = line_ - 1;
    for (const VcdEvent& v : p.events) sink_->on_value(v.probe, v.t, Value{v.bits, v.known}, v.line + base);
    if (p.error) {
      Location at = p.error->where();
      if (at.line) at.line += base;
      throw InputError(at, p.error->message());
    }
    body_ = p.body;
    section_ = p.section;
    pending_value_ = std::move(p.pending);
    time_ = p.time;
    line_ = p.lines + base;
    tail_ = std::move(p.tail);
    return piece.size();
  }

  void feed(std::string_view chunk) override {
    if (done_ || chunk.empty()) return;
    const char* b = chunk.data();
    const char* e = b + chunk.size();
    if (!tail_.empty()) {
      const char* nl = static_cast<const char*>(std::memchr(b, '\n', static_cast<std::size_t>(e - b)));
      if (!nl) {
        tail_.append(b, e);
        if (tail_.size() > kMaxVcdLine) fail_line(line_, "line longer than 16 MiB: not a VCD file");
        return;
      }
      tail_.append(b, nl + 1);
      process(tail_.data(), tail_.data() + tail_.size());
      tail_.clear();
      b = nl + 1;
      if (done_) return;
    }
    const char* last = static_cast<const char*>(memrchr(b, '\n', static_cast<std::size_t>(e - b)));
    if (!last) {
      tail_.assign(b, e);
      return;
    }
    process(b, last + 1);
    tail_.assign(last + 1, e);
  }

  void finish() override {
    if (done_) return;
    if (!tail_.empty()) {
      tail_.push_back('\n');
      unterminated_ = true;  // the file's last line has no newline: it may be cut short
      process(tail_.data(), tail_.data() + tail_.size());
      tail_.clear();
      if (done_) return;
    }
    const std::uint32_t last = line_ > 1 ? line_ - 1 : 1;
    if (mode_ == Mode::header) {
      if (!seen_anything_) fail_line(0, "empty file: no VCD header");
      if (cmd_ != Cmd::none)
        fail_line(cmd_line_, fmt::format("file ends inside {} (no $end: truncated file?)", cmd_name_));
      fail_line(last, "file ends in the header: no $enddefinitions (truncated file?)");
    }
    if (body_ == Body::comment) fail_line(last, "file ends inside $comment (no $end: truncated file?)");
    if (body_ != Body::normal) fail_line(last, "file ends in the middle of a value change (truncated file?)");
    if (!section_.empty())
      fail_line(last, fmt::format("file ends inside {} (no $end: truncated file?)", section_));
    if (!have_time_ && !values_before_time_) sink_->on_start(0);
    sink_->on_end(have_time_ ? start_ : 0, time_);
  }

  bool done() const override { return done_; }

 private:
  enum class Mode : std::uint8_t { header, body };
  enum class Cmd : std::uint8_t { none, timescale, scope, upscope, var, enddefinitions, skip };

  // The reader of one piece of `parent`'s body: the parent's tables (its
  // identifier map shared, read only), at a time stamp, nothing open.
  VcdReader(const VcdReader& parent, CaptureSink& sink, Warnings& warnings)
      : file_(parent.file_), sink_(&sink), warnings_(&warnings), mode_(Mode::body),
        id1_(parent.id1_), fast1_(parent.fast1_), ids_(parent.ids_), have_time_(true),
        values_before_time_(parent.values_before_time_), lists_(parent.lists_) {
    header_.timescale = parent.header_.timescale;
  }

  [[noreturn]] void fail(const char* at, const std::string& msg) const {
    throw InputError({file_, line_, static_cast<std::uint32_t>(at - line_start_ + 1)}, msg);
  }
  [[noreturn]] void fail_line(std::uint32_t line, const std::string& msg) const {
    throw InputError({file_, line, 0}, msg);
  }

  // [p, end) holds whole lines: end[-1] is '\n', which stops every token scan.
  void process(const char* p, const char* end) {
    line_start_ = p;
    while (true) {
      if (mode_ == Mode::body && body_ == Body::normal) p = fast_body(p, end);
      while (p < end) {
        const char c = *p;
        if (c == '\n') {
          ++line_;
          line_start_ = ++p;
        } else if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
          ++p;
        } else {
          break;
        }
      }
      if (p >= end) return;
      const char* t = p;
      while (static_cast<unsigned char>(*p) > ' ') ++p;
      if (p == t) fail(t, fmt::format("unexpected control byte 0x{:02x}: not a VCD file", static_cast<unsigned char>(*t)));
      if (mode_ == Mode::body) {
        p = body_token(t, p);
      } else {
        header_token(t, p);
        if (done_) return;
      }
    }
  }

  // ---- body: the hot path --------------------------------------------------
  // The lines that make up nearly every VCD body — "#123", "1!", "b0101 !"
  // with one-character ids — handled without tokenising. Anything else, and
  // anything wrong, is left at `p` for the general path to handle or explain.
  const char* fast_body(const char* p, const char* end) {
    while (p < end) {
      const char c = *p;
      if (c == '\n') {
        ++line_;
        line_start_ = ++p;
      } else if (c == '#') {
        const char* q = p + 1;
        std::uint64_t v = 0;
        for (unsigned d; (d = static_cast<unsigned>(*q) - '0') < 10; ++q) v = v * 10 + d;
        if (q == p + 1 || q - p > 18 || static_cast<unsigned char>(*q) > ' ') return p;
        const Tick now = static_cast<Tick>(v);
        if (!have_time_ || now < time_ || now > max_tick_) return p;
        time_ = now;
        p = q;
      } else if (c == '0' || c == '1') {
        if (static_cast<unsigned char>(p[1]) <= ' ' || static_cast<unsigned char>(p[2]) > ' ') return p;
        const std::int32_t head = fast1_[static_cast<unsigned char>(p[1])];
        if (head < -1 || !have_time_) return p;
        if (head >= 0) deliver(head, p, p + 1);
        p += 2;
      } else if (c == 'b') {
        const char* q = p + 1;
        while (kBit[static_cast<unsigned char>(*q)]) ++q;
        if (q == p + 1 || *q != ' ' || static_cast<unsigned char>(q[1]) <= ' ' ||
            static_cast<unsigned char>(q[2]) > ' ')
          return p;
        const std::int32_t head = fast1_[static_cast<unsigned char>(q[1])];
        if (head < -1 || !have_time_) return p;
        if (head >= 0) deliver(head, p + 1, q);
        p = q + 2;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++p;
      } else {
        return p;
      }
    }
    return p;
  }

  void deliver(std::int32_t head, const char* vb, const char* ve) {
    const ProbeLists& l = *lists_;
    for (std::int32_t k = head; k >= 0; k = l.next[static_cast<std::size_t>(k)])
      sink_->on_value(static_cast<std::size_t>(k), time_, decode_bits(vb, ve, l.probes[static_cast<std::size_t>(k)].bit), line_);
  }

  // Handles the token [t, e) and returns where scanning resumes.
  const char* body_token(const char* t, const char* e) {
    if (body_ != Body::normal) {
      body_slow(t, e);
      return e;
    }
    switch (*t) {
      case '#': timestamp(t, e); return e;
      case '0': case '1': case 'x': case 'X': case 'z': case 'Z':
      case 'u': case 'U': case 'w': case 'W': case 'l': case 'L': case 'h': case 'H': case '-':
        if (e - t < 2) fail(t, fmt::format("value '{}' has no identifier code", *t));
        change(t + 1, e, t, t + 1);
        return e;
      case 'b': case 'B': {
        for (const char* q = t + 1; q < e; ++q)
          if (!kBit[static_cast<unsigned char>(*q)]) fail(q, fmt::format("bad bit '{}' in vector value", *q));
        if (e - t < 2) fail(t, "vector value without bits");
        // The id normally follows on the same line.
        const char* q = e;
        while (*q == ' ' || *q == '\t') ++q;
        if (*q == '\r' || *q == '\n') {
          pending_value_.assign(t + 1, e);
          body_ = Body::vector_id;
          return e;
        }
        const char* ie = q;
        while (static_cast<unsigned char>(*ie) > ' ') ++ie;
        if (ie == q) fail(q, fmt::format("unexpected control byte 0x{:02x}", static_cast<unsigned char>(*q)));
        change(q, ie, t + 1, e);
        return ie;
      }
      case 'r': case 'R': {
        double d;
        auto r = std::from_chars(t + 1, e, d);
        if (r.ec != std::errc() || r.ptr != e) fail(t, fmt::format("bad real value '{}'", std::string_view(t, static_cast<std::size_t>(e - t))));
        pending_real_ = d;
        body_ = Body::real_id;
        return e;
      }
      case '$': body_keyword(t, e); return e;
      default:
        fail(t, fmt::format("unexpected '{}' in the value change section",
                            printable(std::string_view(t, static_cast<std::size_t>(e - t)))));
    }
  }

  static std::string printable(std::string_view s) {
    std::string out;
    for (unsigned char c : s.substr(0, 40)) {
      if (c >= 0x20 && c < 0x7f) out.push_back(static_cast<char>(c));
      else out += fmt::format("\\x{:02x}", c);
    }
    return out;
  }

  void timestamp(const char* t, const char* e) {
    const char* d = t + 1;
    if (d == e) fail(t, "time stamp '#' without a number");
    std::uint64_t v = 0;
    auto r = std::from_chars(d, e, v);
    if (r.ec != std::errc() || r.ptr != e || v > static_cast<std::uint64_t>(INT64_MAX))
      fail(t, fmt::format("bad time stamp '{}'", printable(std::string_view(t, static_cast<std::size_t>(e - t)))));
    const Tick now = static_cast<Tick>(v);
    // every instant within 2^62 ticks, so that an instant plus a limit in
    // ticks cannot wrap (reports format instants from the ticks, in 128 bits)
    if (now > max_tick_)
      fail(t, fmt::format("time stamp #{} at {} is beyond 2^62 ticks ({}), the longest capture servoscope holds", now,
                          header_.timescale.to_string(),
                          format_clock(static_cast<__int128>(max_tick_) * header_.timescale.fs_per_tick, 0)));
    if (!have_time_) {
      have_time_ = true;
      start_ = values_before_time_ ? 0 : now;
      if (!values_before_time_) sink_->on_start(start_);
    } else if (now < time_) {
      if (unterminated_)
        fail(t, fmt::format("file ends inside a time stamp: #{} after #{} on a last line without a newline "
                            "(truncated file?)",
                            now, time_));
      fail(t, fmt::format("time goes backwards: #{} after #{}", now, time_));
    }
    time_ = now;
  }

  std::int32_t lookup(const char* b, const char* e) const {
    if (e - b == 1) return id1_[static_cast<unsigned char>(*b)];
    auto it = ids_->find(std::string_view(b, static_cast<std::size_t>(e - b)));
    return it == ids_->end() ? -1 : it->second;
  }

  // A change of id [ib, ie) to value bits [vb, ve).
  void change(const char* ib, const char* ie, const char* vb, const char* ve) {
    const std::int32_t sig = lookup(ib, ie);
    if (sig < 0)
      fail(ib, fmt::format("unknown identifier code '{}' (no $var declares it)",
                           printable(std::string_view(ib, static_cast<std::size_t>(ie - ib)))));
    if (!have_time_) first_value_before_time();
    deliver(lists_->head[static_cast<std::size_t>(sig)], vb, ve);
  }

  // Values before the first time stamp (simavr writes no #0) are at time 0.
  void first_value_before_time() {
    if (!values_before_time_) sink_->on_start(0);
    values_before_time_ = true;
  }

  void body_slow(const char* t, const char* e) {
    std::string_view tok(t, static_cast<std::size_t>(e - t));
    switch (body_) {
      case Body::comment:
        if (tok == "$end") body_ = Body::normal;
        return;
      case Body::vector_id:
        body_ = Body::normal;
        change(t, e, pending_value_.data(), pending_value_.data() + pending_value_.size());
        return;
      case Body::real_id: {
        body_ = Body::normal;
        const std::int32_t sig = lookup(t, e);
        if (sig < 0) fail(t, fmt::format("unknown identifier code '{}' (no $var declares it)", printable(tok)));
        if (!have_time_) first_value_before_time();
        // a real's probes get the double's bits (a pose, a horn angle)
        const ProbeLists& l = *lists_;
        for (std::int32_t k = l.head[static_cast<std::size_t>(sig)]; k >= 0; k = l.next[static_cast<std::size_t>(k)])
          sink_->on_value(static_cast<std::size_t>(k), time_, Value{std::bit_cast<std::uint64_t>(pending_real_), true}, line_);
        return;
      }
      case Body::normal: return;
    }
  }

  static std::string_view section_name(std::string_view kw) {
    for (std::string_view s : {"$dumpvars", "$dumpall", "$dumpon", "$dumpoff"})
      if (kw == s) return s;  // a literal, which outlives the token
    return {};
  }

  void body_keyword(const char* t, const char* e) {
    std::string_view kw(t, static_cast<std::size_t>(e - t));
    if (kw == "$comment") {
      body_ = Body::comment;
    } else if (auto s = section_name(kw); !s.empty()) {
      if (!section_.empty()) fail(t, fmt::format("{} inside {} (missing $end)", kw, section_));
      section_ = s;
    } else if (kw == "$end") {
      if (section_.empty()) fail(t, "$end without an open $dumpvars/$dumpall/$dumpon/$dumpoff");
      section_ = {};
    } else {
      fail(t, fmt::format("unexpected {} after $enddefinitions", printable(kw)));
    }
  }

  // ---- header ----------------------------------------------------------------
  void header_token(const char* t, const char* e) {
    std::string_view tok(t, static_cast<std::size_t>(e - t));
    seen_anything_ = true;
    if (cmd_ == Cmd::none) {
      if (tok[0] != '$')
        fail(t, fmt::format("expected a $keyword such as $var or $scope, found '{}': not a VCD header", printable(tok)));
      cmd_line_ = line_;
      cmd_col_ = static_cast<std::uint32_t>(t - line_start_ + 1);
      cmd_name_ = tok;
      args_.clear();
      if (tok == "$timescale") cmd_ = Cmd::timescale;
      else if (tok == "$scope") cmd_ = Cmd::scope;
      else if (tok == "$upscope") cmd_ = Cmd::upscope;
      else if (tok == "$var") cmd_ = Cmd::var;
      else if (tok == "$enddefinitions") cmd_ = Cmd::enddefinitions;
      else if (tok == "$date" || tok == "$version" || tok == "$comment") cmd_ = Cmd::skip;
      else if (tok == "$end") fail(t, "$end without a command to close");
      else if (tok == "$dumpvars" || tok == "$dumpall" || tok == "$dumpon" || tok == "$dumpoff")
        fail(t, fmt::format("{} before $enddefinitions", tok));
      else {
        warnings_->add({file_, line_, cmd_col_}, fmt::format("unknown header command {} skipped", printable(tok)));
        cmd_ = Cmd::skip;
      }
      return;
    }
    if (tok == "$end") {
      end_command();
      cmd_ = Cmd::none;
      return;
    }
    if (cmd_ == Cmd::skip) return;
    // '$' alone or '$x' can be an identifier code; only a keyword means a missing $end.
    if (args_.size() != 2 && is_header_keyword(tok))
      fail(t, fmt::format("{} inside {} (missing $end?)", tok, cmd_name_));
    // a name may hold spaces, but a declaration of this many words has lost its $end
    if (args_.size() >= kMaxWords) fail(t, fmt::format("{} of more than {} words (missing $end?)", cmd_name_, kMaxWords));
    args_.emplace_back(tok);
  }

  static bool is_header_keyword(std::string_view t) {
    for (std::string_view k : {"$var", "$scope", "$upscope", "$timescale", "$enddefinitions", "$date", "$version",
                               "$comment", "$dumpvars"})
      if (t == k) return true;
    return false;
  }

  [[noreturn]] void fail_cmd(const std::string& msg) const {
    throw InputError({file_, cmd_line_, cmd_col_}, msg);
  }

  void end_command() {
    switch (cmd_) {
      case Cmd::timescale: {
        std::string s;
        for (auto& a : args_) s += a;
        std::size_t digits = 0;
        while (digits < s.size() && s[digits] >= '0' && s[digits] <= '9') ++digits;
        auto ts = parse_timescale(std::string_view(s).substr(0, digits), std::string_view(s).substr(digits));
        if (!ts) fail_cmd(fmt::format("bad $timescale '{}': expected 1, 10 or 100 and s, ms, us, ns, ps or fs", printable(s)));
        header_.timescale = *ts;
        break;
      }
      case Cmd::scope:
        if (args_.size() < 2) fail_cmd("$scope needs a type and a name");
        scopes_.push_back(args_[1]);
        break;
      case Cmd::upscope:
        if (scopes_.empty()) fail_cmd("$upscope without an open $scope");
        scopes_.pop_back();
        break;
      case Cmd::var: declare_var(); break;
      case Cmd::enddefinitions: start_body(); break;
      case Cmd::skip: case Cmd::none: break;
    }
  }

  void declare_var() {
    if (args_.size() < 4) fail_cmd("$var needs a type, a size, an identifier code and a name");
    // limits that keep the header's memory bounded (about 250 B a declaration)
    if (header_.vars.size() >= kMaxVars)
      fail_cmd(fmt::format("more than {} $var declarations: not a capture servoscope reads", kMaxVars));
    if (args_[2].size() > kMaxName || args_[3].size() > kMaxName)
      fail_cmd(fmt::format("an identifier or a name longer than {} bytes", kMaxName));
    VarInfo v;
    v.type = args_[0];
    unsigned width = 0;
    auto r = std::from_chars(args_[1].data(), args_[1].data() + args_[1].size(), width);
    if (r.ec != std::errc() || r.ptr != args_[1].data() + args_[1].size() || width == 0)
      fail_cmd(fmt::format("bad $var size '{}'", printable(args_[1])));
    v.width = width;
    v.id = args_[2];
    // The name runs to the range, if any, or to $end: sigrok writes channel
    // names with spaces unescaped ("$var wire 1 ! High-Side PWM $end"), so a
    // word after the name is part of it unless it opens a range ("[7:0]").
    std::size_t range_at = 4;
    while (range_at < args_.size() && !args_[range_at].starts_with("[")) ++range_at;
    std::string name = args_[3];
    for (std::size_t i = 4; i < range_at; ++i) name += " " + args_[i];
    if (name.size() > kMaxName) fail_cmd(fmt::format("an identifier or a name longer than {} bytes", kMaxName));
    if (!name.empty() && name[0] == '\\') name.erase(0, 1);  // escaped identifier
    std::string range;
    for (std::size_t i = range_at; i < args_.size(); ++i) range += args_[i];
    if (range.empty()) {
      // a range glued to the name: "data[7:0]" (a bit like "a[3]" stays a name)
      auto lb = name.find('[');
      if (lb != std::string::npos && name.back() == ']' && name.find(':', lb) != std::string::npos) {
        range = name.substr(lb);
        name.erase(lb);
      }
    }
    if (!range.empty()) parse_range(range, v);
    v.name = name;
    for (auto& s : scopes_) v.path += s + ".";
    v.path += name;
    v.is_real = v.type == "real" || v.type == "realtime" || v.type == "shortreal";
    v.line = cmd_line_;
    auto it = id_index(v.id);
    if (it < 0) {
      it = static_cast<std::int32_t>(header_.signal_count++);
      if (v.id.size() == 1) id1_[static_cast<unsigned char>(v.id[0])] = it;
      else own_ids_.emplace(v.id, it);
      signal_width_.push_back(v.width);
    } else if (signal_width_[static_cast<std::size_t>(it)] != v.width) {
      warnings_->add({file_, cmd_line_, cmd_col_},
                    fmt::format("identifier '{}' declared again with size {} (was {})", v.id, v.width,
                                signal_width_[static_cast<std::size_t>(it)]));
    }
    v.signal = static_cast<std::uint32_t>(it);
    header_.vars.push_back(std::move(v));
  }

  std::int32_t id_index(const std::string& id) const { return lookup(id.data(), id.data() + id.size()); }

  void parse_range(const std::string& range, VarInfo& v) {
    // [msb:lsb] or [bit]
    if (range.size() < 3 || range.front() != '[' || range.back() != ']') {
      warnings_->add({file_, cmd_line_, cmd_col_}, fmt::format("range '{}' not understood, ignored", printable(range)));
      return;
    }
    std::string_view in(range.data() + 1, range.size() - 2);
    auto colon = in.find(':');
    int msb = 0, lsb = 0;
    auto num = [&](std::string_view s, int& out) {
      auto rr = std::from_chars(s.data(), s.data() + s.size(), out);
      return rr.ec == std::errc() && rr.ptr == s.data() + s.size();
    };
    bool ok = colon == std::string_view::npos ? num(in, msb) && num(in, lsb)
                                              : num(in.substr(0, colon), msb) && num(in.substr(colon + 1), lsb);
    if (!ok) {
      warnings_->add({file_, cmd_line_, cmd_col_}, fmt::format("range '{}' not understood, ignored", printable(range)));
      return;
    }
    v.msb = msb;
    v.lsb = lsb;
  }

  void start_body() {
    mode_ = Mode::body;
    ProbeLists& l = own_lists_;
    l.probes = sink_->on_header(header_);
    l.head.assign(header_.signal_count, -1);
    l.next.assign(l.probes.size(), -1);
    // build each signal's list of probes, in probe order
    for (std::size_t k = l.probes.size(); k-- > 0;) {
      auto s = l.probes[k].signal;
      if (s >= header_.signal_count) throw std::logic_error("probe of an undeclared signal");
      l.next[k] = l.head[s];
      l.head[s] = static_cast<std::int32_t>(k);
    }
    // one-character ids: probe list head, -1 when not followed, -2 undeclared
    fast1_.fill(-2);
    for (std::size_t c = 0; c < 256; ++c)
      if (id1_[c] >= 0) fast1_[c] = l.head[static_cast<std::size_t>(id1_[c])];
    if (l.probes.empty()) done_ = true;
  }

  std::string file_;
  CaptureSink* sink_;
  Warnings* warnings_;
  std::string tail_;
  std::uint32_t line_ = 1;
  const char* line_start_ = nullptr;
  Mode mode_ = Mode::header;
  bool done_ = false;
  bool seen_anything_ = false;

  // header state
  Cmd cmd_ = Cmd::none;
  std::string cmd_name_;
  std::uint32_t cmd_line_ = 0, cmd_col_ = 0;
  std::vector<std::string> args_;
  std::vector<std::string> scopes_;
  CaptureHeader header_;
  bool unterminated_ = false;  // reading the last line, which had no newline
  static constexpr Tick max_tick_ = kMaxTick;  // the latest instant a capture holds (base/time.hpp)
  std::array<std::int32_t, 256> id1_;
  std::array<std::int32_t, 256> fast1_;
  IdMap own_ids_;                // multi-character ids (a piece's reader has none: it reads its parent's)
  const IdMap* ids_ = &own_ids_;
  std::vector<std::uint32_t> signal_width_;

  // body state
  Body body_ = Body::normal;
  std::string_view section_;  // open $dumpvars etc., points at a literal below
  std::string pending_value_;
  double pending_real_ = 0;  // a real value waiting for its id
  Tick time_ = 0, start_ = 0;
  bool have_time_ = false, values_before_time_ = false;
  // The probes the sink asked for, and for each signal the first of its
  // probes and for each probe the next of its signal's: set once, at the
  // header, then only read, so a piece's reader reads its parent's (a copy
  // per piece had cost 4 MB a piece of a VCD of 10^6 declarations).
  struct ProbeLists {
    std::vector<Probe> probes;
    std::vector<std::int32_t> head, next;
  };
  ProbeLists own_lists_;
  const ProbeLists* lists_ = &own_lists_;
};

}  // namespace

std::unique_ptr<Reader> make_vcd_reader(std::string file, CaptureSink& sink, Warnings& warnings) {
  return std::make_unique<VcdReader>(std::move(file), sink, warnings);
}

}  // namespace servoscope

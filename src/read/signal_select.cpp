#include "servoscope/read/signal_select.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <vector>

#include "servoscope/base/diagnostic.hpp"
#include "servoscope/base/text.hpp"

namespace servoscope {
namespace {

std::string describe(const VarInfo& v) {
  std::string s = v.path;
  if (v.width > 1) {
    if (v.msb >= 0) s += fmt::format("[{}:{}]", v.msb, v.lsb);
    else s += fmt::format(" ({} bits)", v.width);
  }
  if (v.is_real) s += " (real)";
  return s + fmt::format(" id:{}", v.id);
}

std::string candidates(const CaptureHeader& h, const std::vector<const VarInfo*>& only = {}) {
  std::vector<const VarInfo*> list = only;
  if (list.empty())
    for (auto& v : h.vars) list.push_back(&v);
  std::string out;
  std::size_t shown = 0;
  for (auto* v : list) {
    if (shown == 30) {
      out += fmt::format("\n  … and {} more (servoscope signals FILE lists them all)", list.size() - shown);
      break;
    }
    out += "\n  " + describe(*v);
    ++shown;
  }
  return out;
}

bool matches(const VarInfo& v, std::string_view q) {
  if (q.starts_with("id:")) return v.id == q.substr(3);
  if (v.name == q || v.path == q) return true;
  return v.path.size() > q.size() && v.path.ends_with(q) && v.path[v.path.size() - q.size() - 1] == '.';
}

// The same, case ignored: the second try, after an exact match found nothing.
bool matches_ci(const VarInfo& v, std::string_view q) {
  if (q.starts_with("id:")) return false;
  if (iequals(v.name, q) || iequals(v.path, q)) return true;
  return v.path.size() > q.size() && iequals(std::string_view(v.path).substr(v.path.size() - q.size()), q) &&
         v.path[v.path.size() - q.size() - 1] == '.';
}

// Distinct signals among the declarations matching q (first declaration each).
// Whether signal v.signal was seen before: one flag a signal, so that a
// capture of a million declarations is read in linear time.
class SeenSignals {
 public:
  explicit SeenSignals(const CaptureHeader& h) : seen_(h.signal_count, false) {}
  bool first(const VarInfo& v) {
    if (v.signal >= seen_.size()) seen_.resize(v.signal + 1, false);
    if (seen_[v.signal]) return false;
    seen_[v.signal] = true;
    return true;
  }

 private:
  std::vector<bool> seen_;
};

std::vector<const VarInfo*> find(const CaptureHeader& h, std::string_view q) {
  std::vector<const VarInfo*> out;
  for (auto match : {matches, matches_ci}) {
    SeenSignals seen(h);
    for (auto& v : h.vars)
      if (match(v, q) && seen.first(v)) out.push_back(&v);
    if (!out.empty()) break;
  }
  return out;
}

// The channels the instrument numbers `n`.
std::vector<const VarInfo*> find_number(const CaptureHeader& h, int n) {
  std::vector<const VarInfo*> out;
  SeenSignals seen(h);
  for (auto& v : h.vars)
    if (v.number == n && seen.first(v)) out.push_back(&v);
  return out;
}

bool numbered(const CaptureHeader& h) {
  return std::any_of(h.vars.begin(), h.vars.end(), [](const VarInfo& v) { return v.number >= 0; });
}

// "NAME[N]" → NAME and N
bool split_bit(std::string_view q, std::string_view& base, int& bit) {
  if (q.size() < 4 || q.back() != ']') return false;
  auto lb = q.rfind('[');
  if (lb == std::string_view::npos || lb == 0) return false;
  auto num = q.substr(lb + 1, q.size() - lb - 2);
  auto r = std::from_chars(num.data(), num.data() + num.size(), bit);
  if (r.ec != std::errc() || r.ptr != num.data() + num.size()) return false;
  base = q.substr(0, lb);
  return true;
}

SignalChoice choose(const CaptureHeader& h, const std::string& file, std::string_view query, bool one_bit) {
  if (query.empty()) {
    std::vector<const VarInfo*> bits;
    SeenSignals seen(h);
    for (auto& v : h.vars)
      if (v.width == 1 && !v.is_real && seen.first(v)) bits.push_back(&v);
    if (bits.size() == 1) return {{bits[0]->signal, -1}, bits[0]->path};
    if (bits.empty())
      throw InputError({file, 0, 0}, "no 1-bit signal in this capture; choose a bit with --signal NAME[N]:" +
                                         candidates(h));
    throw AmbiguousSignal({file, 0, 0},
                          fmt::format("{} 1-bit signals in this capture; choose one with --signal:", bits.size()) +
                              candidates(h, bits));
  }
  auto found = find(h, query);
  int bit = -1;
  std::string_view base;
  if (found.empty() && split_bit(query, base, bit)) {
    found = find(h, base);
    if (found.size() == 1) {
      const VarInfo& v = *found[0];
      int pos = bit;
      if (v.msb >= 0) pos = v.msb >= v.lsb ? bit - v.lsb : v.lsb - bit;
      if (v.is_real || pos < 0 || static_cast<unsigned>(pos) >= v.width)
        throw InputError({file, 0, 0}, fmt::format("'{}' has no bit {}: {}", base, bit, describe(v)));
      return {{v.signal, pos}, fmt::format("{}[{}]", v.path, bit)};
    }
  }
  if (const int n = instrument_number(query); found.empty() && n >= 0) {
    if (numbered(h)) {
      // the instrument's own number: Saleae's Channel 3, a scope's CH3
      found = find_number(h, n);
    } else if (h.first_is_default && n >= 1 && static_cast<std::size_t>(n) <= h.vars.size()) {
      // channels without numbers (a CSV's "volts" column): the n-th, 1 for the first
      return {{h.vars[static_cast<std::size_t>(n) - 1].signal, -1}, h.vars[static_cast<std::size_t>(n) - 1].path};
    }
  }
  if (found.empty())
    throw InputError({file, 0, 0}, fmt::format("no signal '{}' in this capture; it has:", query) + candidates(h));
  if (found.size() > 1)
    throw InputError({file, 0, 0},
                     fmt::format("'{}' names {} different signals; give a longer path or an id:", query, found.size()) +
                         candidates(h, found));
  const VarInfo& v = *found[0];
  if (v.is_real)
    throw InputError({file, 0, 0}, fmt::format("'{}' is a real (analog) variable; servoscope measures logic signals", query));
  if (one_bit && v.width > 1)
    throw InputError({file, 0, 0},
                     fmt::format("'{}' is {} bits wide; choose one bit, e.g. --signal '{}[{}]'", query, v.width, v.name,
                                 v.msb >= 0 ? v.lsb : 0));
  return {{v.signal, -1}, v.path};
}

}  // namespace

int instrument_number(std::string_view s) {
  for (std::string_view prefix : {"channel", "ch"})
    if (istarts_with(s, prefix)) {
      s.remove_prefix(prefix.size());
      break;
    }
  while (!s.empty() && (s.front() == ' ' || s.front() == '_')) s.remove_prefix(1);
  int n = -1;
  if (s.empty() || s.size() > 4) return -1;
  auto r = std::from_chars(s.data(), s.data() + s.size(), n);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && n >= 0 ? n : -1;
}

SignalChoice select_signal(const CaptureHeader& header, const std::string& file, std::string_view query) {
  return choose(header, file, query, true);
}

SignalChoice select_value(const CaptureHeader& header, const std::string& file, std::string_view query) {
  return choose(header, file, query, false);
}

}  // namespace servoscope

#include "servoscope/para/para.hpp"

#include <fmt/format.h>

#include <cmath>

namespace servoscope::para {

std::string_view state_name(int s) {
  static constexpr std::array<std::string_view, kStates + 1> names{
      "no decision",
      "true",
      "false",
      "inconsistent",
      "paracomplete",
      "quasi-true tending to inconsistent",
      "quasi-inconsistent tending to true",
      "quasi-true tending to paracomplete",
      "quasi-paracomplete tending to true",
      "quasi-false tending to paracomplete",
      "quasi-paracomplete tending to false",
      "quasi-false tending to inconsistent",
      "quasi-inconsistent tending to false"};
  return s >= 0 && s <= kStates ? names[static_cast<std::size_t>(s)] : "?";
}

std::string_view state_symbol(int s) {
  static constexpr std::array<std::string_view, kStates + 1> symbols{
      "-", "V", "F", "⊤", "⊥", "QV→⊤", "Q⊤→V", "QV→⊥", "Q⊥→V", "QF→⊥", "Q⊥→F", "QF→⊤", "Q⊤→F"};
  return s >= 0 && s <= kStates ? symbols[static_cast<std::size_t>(s)] : "?";
}

int state_of(int mu, int lambda, const pa_control& c, Chain chain) {
  const auto m = static_cast<int16_t>(mu), l = static_cast<int16_t>(lambda);
  return chain == Chain::seed ? pa_state_seed(m, l, &c) : pa_state(m, l, &c);
}

Evaluation evaluate(int mu, int lambda, const pa_control& c, Chain chain) {
  Evaluation e;
  e.mu = mu;
  e.lambda = lambda;
  e.gc = mu - lambda;
  e.gct = mu + lambda - PA_PER_UNIT;
  e.state = state_of(mu, lambda, c, chain);
  const double gc = e.gc / 1000.0, gct = e.gct / 1000.0;
  e.interval = 1.0 - std::fabs(gct);
  const double d = std::hypot(1.0 - std::fabs(gc), gct);
  e.real_certainty = gc >= 0 ? 1.0 - d : d - 1.0;
  e.resultant_evidence = (e.real_certainty + 1.0) / 2.0;
  return e;
}

std::optional<int> parse_permille(std::string_view t) {
  if (t.empty()) return std::nullopt;
  bool neg = false;
  if (t[0] == '-' || t[0] == '+') {
    neg = t[0] == '-';
    t.remove_prefix(1);
  }
  long whole = 0;
  std::size_t i = 0;
  for (; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i) {
    whole = whole * 10 + (t[i] - '0');
    if (whole > 1000) return std::nullopt;
  }
  const bool had_whole = i > 0;
  long frac = 0;
  int digits = 0;
  if (i < t.size() && t[i] == '.') {
    for (++i; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i) {
      if (++digits > 3) {
        if (t[i] != '0') return std::nullopt;  // more precision than per-mille
        continue;
      }
      frac = frac * 10 + (t[i] - '0');
    }
  }
  if (i != t.size() || (!had_whole && digits == 0)) return std::nullopt;
  for (int d = std::min(digits, 3); d < 3; ++d) frac *= 10;
  const long v = whole * 1000 + frac;
  return static_cast<int>(neg ? -v : v);
}

std::string format_permille(int pm) {
  std::string s = fmt::format("{}{}.{:03d}", pm < 0 ? "-" : "", std::abs(pm) / 1000, std::abs(pm) % 1000);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

GridCounts grid(int step, const pa_control& c, Chain chain) {
  GridCounts g;
  for (int mu = 0; mu <= PA_PER_UNIT; mu += step)
    for (int la = 0; la <= PA_PER_UNIT; la += step) {
      ++g.points;
      ++g.states[static_cast<std::size_t>(state_of(mu, la, c, chain))];
    }
  return g;
}

}  // namespace servoscope::para

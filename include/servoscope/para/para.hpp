// The Para-analyzer on the host: the exact C chain of para_analyzer.h plus
// what a person wants to see of it — names, the continuous values of the
// paraconsistent analysis node, and grid counts over the unit square.
#pragma once
#define SERVOSCOPE_HEADER_STAGE SERVOSCOPE_STAGE_PARA
#include "servoscope/base/stage.hpp"
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "servoscope/para/para_analyzer.h"

namespace servoscope::para {

inline constexpr int kStates = 12;
enum class Chain : std::uint8_t { canonical, seed };

std::string_view state_name(int state);    // "quasi-true tending to inconsistent"; 0: "no decision"
std::string_view state_symbol(int state);  // "V", "F", "⊤", "⊥", "QV→⊤", …; 0: "-"

struct Evaluation {
  int mu = 0, lambda = 0;  // per-mille
  int gc = 0, gct = 0;     // per-mille
  int state = 0;
  // paraconsistent analysis node (continuous, for a proportional steering value)
  double interval = 0;            // φ = 1 − |Gct|
  double real_certainty = 0;      // Gcr
  double resultant_evidence = 0;  // μER = (Gcr + 1) / 2
};

Evaluation evaluate(int mu, int lambda, const pa_control& c, Chain chain = Chain::canonical);
int state_of(int mu, int lambda, const pa_control& c, Chain chain = Chain::canonical);

// An exact decimal such as "0.57", "-0.5" or "1" in per-mille; nullopt when
// it is not a number or has more than three decimals.
std::optional<int> parse_permille(std::string_view text);
std::string format_permille(int pm);  // 570 → "0.57", -500 → "-0.5", 1000 → "1"

struct GridCounts {
  std::uint64_t points = 0;
  std::array<std::uint64_t, kStates + 1> states{};  // [0] = no state
};
// Every point (i·step, j·step) of the unit square, step in per-mille (1..1000).
GridCounts grid(int step, const pa_control& c, Chain chain);

}  // namespace servoscope::para

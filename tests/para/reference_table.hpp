// The Para-analyzer's reference table, transcribed for the tests from
// ../shared/reference/para-analyzer.md independently of the shared C header:
// the truth that test_para and the CLI's para goldens are checked against.
#pragma once
#include <array>
#include <cstdlib>

#include "servoscope/para/para_analyzer.h"

namespace servoscope::test {

// The conditions of the reference table of ../shared/reference/para-analyzer.md,
// each evaluated on its own at a point (holds[s] for state s): written
// independently of the header's nested form.
inline std::array<bool, 13> conditions(int mu, int la, const pa_control& c) {
  const int gc = mu - la, gct = mu + la - 1000;
  const int agc = std::abs(gc), agct = std::abs(gct);
  return {false,
          gc >= c.c1,
          gc <= c.c2,
          gct >= c.c3,
          gct <= c.c4,
          0 <= gc && gc < c.c1 && 0 <= gct && gct < c.c3 && gc >= gct,
          0 <= gc && gc < c.c1 && 0 <= gct && gct < c.c3 && gc < gct,
          0 <= gc && gc < c.c1 && c.c4 < gct && gct <= 0 && gc >= agct,
          0 <= gc && gc < c.c1 && c.c4 < gct && gct <= 0 && gc < agct,
          c.c2 < gc && gc <= 0 && c.c4 < gct && gct <= 0 && agc >= agct,
          c.c2 < gc && gc <= 0 && c.c4 < gct && gct <= 0 && agc < agct,
          c.c2 < gc && gc <= 0 && 0 <= gct && gct < c.c3 && agc >= gct,
          c.c2 < gc && gc <= 0 && 0 <= gct && gct < c.c3 && agc < gct};
}

// The table tested in order: the first condition that holds wins.
inline int reference_state(int mu, int la, const pa_control& c) {
  const auto holds = conditions(mu, la, c);
  for (int s = 1; s <= 12; ++s)
    if (holds[static_cast<std::size_t>(s)]) return s;
  return 0;
}

}  // namespace servoscope::test

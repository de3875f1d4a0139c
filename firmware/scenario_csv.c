/* Host build: prints the corridor scenario as the sensor log servoscope reads
 * (time_s,s1..s6), one row per frame at the instant the firmware samples it
 * (the Timer1 overflow ending frame n, n ≥ 1), and the state the shared
 * decision code gives on stderr for a quick look. */
#include <stdio.h>

#include "corridor_decide.h"
#include "corridor_scenario.h"

int main(void) {
  unsigned frame = 1;
  printf("time_s,s1,s2,s3,s4,s5,s6\n");
  for (unsigned s = 0; s < CORRIDOR_SEGMENTS; ++s) {
    const corridor_segment* g = &corridor_scenario[s];
    fprintf(stderr, "segment %2u: state %u\n", s, corridor_decide(g->cm));
    for (unsigned f = 0; f < g->frames; ++f, ++frame)
      printf("%.3f,%u,%u,%u,%u,%u,%u\n", frame * CORRIDOR_FRAME_S, g->cm[0], g->cm[1], g->cm[2], g->cm[3], g->cm[4],
             g->cm[5]);
  }
  return 0;
}

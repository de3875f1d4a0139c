// libFuzzer harness: the TOML files servoscope reads — a spec, a bench
// file and a world file (check --world, scripts/corridor) — through the TOML
// pre-checks, toml++ and each schema's checks, and, for a spec that loads,
// `servoscope spec`'s summary; for a world that loads, what its sensors see
// from the start (the geometry the loop runs each step). (The file reading
// before them is load_spec's and load_bench's only other step.)
#include <sstream>

#include "harness.hpp"
#include "servoscope/check/bench.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/check/world_file.hpp"
#include "servoscope/world/geometry.hpp"
#include "servoscope/report/report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(fuzz::text(data, size));
  fuzz::accept_input_errors([&] {
    const servoscope::Spec spec = servoscope::parse_spec(text, "fuzz-spec.toml");
    std::ostringstream out;
    servoscope::write_spec_text(out, spec);
  });
  fuzz::accept_input_errors([&] { (void)servoscope::parse_bench(text, "fuzz/bench.toml"); });
  fuzz::accept_input_errors([&] {
    const servoscope::World w = servoscope::parse_world(text, "fuzz-world.toml");
    for (double a : w.sensors.angles_deg)
      (void)servoscope::sensor_range(w.robot.start, w.robot.heading_deg + a, w.sensors.beam_deg, w.sensors.range_m, w.walls);
    (void)servoscope::bicycle_step(w.robot, {w.robot.start, w.robot.heading_deg}, 30, 0.001);
  });
  return 0;
}

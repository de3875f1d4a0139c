// libFuzzer harness: the schedule `generate --schedule` reads, and the pulse
// train it plans under the bundled spec (the generator's truth).
#include "harness.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/generate/pulse_train.hpp"
#include "servoscope/generate/schedule.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const servoscope::Spec spec = servoscope::load_spec(fuzz::source_path("specs/corridor-robot.toml"));
  fuzz::accept_input_errors([&] {
    const servoscope::Schedule s = servoscope::parse_schedule(fuzz::text(data, size), "fuzz-schedule");
    for (const auto& seg : s) servoscope::commanded_width(seg, spec);
    servoscope::plan_pulses(s, spec);
  });
  return 0;
}

// libFuzzer harness: the JSON of an earlier run that `servoscope diff`
// reads (check --json output): a pulse train's, each of its signals compared
// with itself and with the first; and a Dynamixel bus's, compared with itself.
#include "harness.hpp"
#include "servoscope/check/diff.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(fuzz::text(data, size));
  const servoscope::Spec limits;
  fuzz::accept_input_errors([&] {
    const auto runs = servoscope::parse_run_json(text, "fuzz-run.json");
    for (const auto& r : runs) {
      (void)servoscope::diff_runs(r, r, limits);
      (void)servoscope::diff_runs(runs.front(), r, limits);
    }
  });
  fuzz::accept_input_errors([&] {
    const auto bus = servoscope::parse_bus_json(text, "fuzz-bus.json");
    (void)servoscope::diff_buses(bus, bus, limits);
  });
  return 0;
}

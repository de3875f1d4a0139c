// libFuzzer harness: the JSON of an earlier run that `servoscope diff`
// reads (check --json output), and the comparison of each of its signals
// with itself and with the first.
#include "harness.hpp"
#include "servoscope/check/diff.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::accept_input_errors([&] {
    const auto runs = servoscope::parse_run_json(std::string(fuzz::text(data, size)), "fuzz-run.json");
    const servoscope::Spec limits;
    for (const auto& r : runs) {
      (void)servoscope::diff_runs(r, r, limits);
      (void)servoscope::diff_runs(runs.front(), r, limits);
    }
  });
  return 0;
}

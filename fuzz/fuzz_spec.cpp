// libFuzzer harness: the TOML files servoscope reads — a spec and a bench
// file — through the TOML pre-checks, toml++ and each schema's checks, and,
// for a spec that loads, `servoscope spec`'s summary. (The file reading
// before them is load_spec's and load_bench's only other step.)
#include <sstream>

#include "harness.hpp"
#include "servoscope/check/bench.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/report/report.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(fuzz::text(data, size));
  fuzz::accept_input_errors([&] {
    const servoscope::Spec spec = servoscope::parse_spec(text, "fuzz-spec.toml");
    std::ostringstream out;
    servoscope::write_spec_text(out, spec);
  });
  fuzz::accept_input_errors([&] { (void)servoscope::parse_bench(text, "fuzz/bench.toml"); });
  return 0;
}

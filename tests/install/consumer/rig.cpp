// A hardware-in-the-loop rig's use of servoscope: read a capture, check it
// against a spec, print the figures. Links servoscope::core, nothing else.
#include <cstdio>
#include <exception>
#include <string>

#include "servoscope/check/analysis.hpp"
#include "servoscope/check/spec.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: rig CAPTURE SIGNAL SPEC\n");
    return 2;
  }
  try {
    const servoscope::Spec spec = servoscope::load_spec(argv[3]);
    servoscope::AnalysisOptions o;
    o.signal = argv[2];
    o.spec = &spec;
    const servoscope::FileResult r = servoscope::analyse(argv[1], o);
    std::printf("pulses %llu min_s %.9f max_s %.9f verdict %s\n", static_cast<unsigned long long>(r.pulses()),
                r.timescale.seconds(r.width.min()), r.timescale.seconds(r.width.max()),
                std::string(r.verdict()).c_str());
    return r.passed() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}

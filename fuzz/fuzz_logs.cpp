// libFuzzer harness: the logs that travel beside a capture — a sensor log
// (time_s,s1..s6: the Para-analyzer's input) and a state log
// (time_s,state) — read every way the CLI reads them: `para --sensors`
// (evidence rows and the trajectory plot's points), `generate --sensors`
// (a schedule) and `check --sensors` / `--states` on the bundled corridor
// capture, with every report written.
#include <sstream>

#include "capture_harness.hpp"
#include "harness.hpp"
#include "servoscope/check/analysis.hpp"
#include "servoscope/check/spec.hpp"
#include "servoscope/generate/schedule.hpp"
#include "servoscope/read/sensor_log.hpp"
#include "servoscope/report/report.hpp"

using namespace servoscope;

namespace {

// servoscope generate --spec specs/corridor-robot.toml --schedule '100ms state=3; 100ms state=7' --state-signal PORTD
constexpr std::string_view kCapture = R"($timescale 1 ns $end
$var wire 1 ! servo $end
$var wire 8 " PORTD $end
$enddefinitions $end
#0
0!
b00000011 "
#1000000
1!
#2583333
0!
#21000000
1!
#22583333
0!
#41000000
1!
#42583333
0!
#61000000
1!
#62583333
0!
#81000000
1!
#82583333
0!
#100000000
b00000111 "
#101000000
1!
#102166667
0!
#121000000
1!
#122166667
0!
#141000000
1!
#142166667
0!
#161000000
1!
#162166667
0!
#181000000
1!
#182166667
0!
#200000000
)";

void check_with(const Spec& spec, std::string sensors, std::string states, std::uint64_t choice) {
  MemorySource capture(kCapture);
  AnalysisOptions o;
  o.source = &capture;
  o.signal = "servo";
  o.spec = &spec;
  o.sensors_log = std::move(sensors);
  o.states_log = std::move(states);
  o.max_violations = 20;
  std::vector<FileOutcome> outcomes(1);
  outcomes[0].file = "capture.vcd";
  try {
    outcomes[0].result = analyse("capture.vcd", o);
  } catch (const InputError& e) {
    outcomes[0].error = e.what();
  }
  fuzz::write_reports(outcomes, &spec, choice);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Spec spec = load_spec(fuzz::source_path("specs/corridor-robot.toml"));
  const std::string log = fuzz::scratch_file("log.csv", fuzz::text(data, size));

  // read as the log its header makes it (a `state` column: a state log)
  bool states = false;
  try {
    const CsvLog header(log);
    for (const auto& c : header.columns()) states = states || c == "state";
  } catch (const InputError&) {
    return 0;  // no header: every reader stops at it, as this one did
  }
  fuzz::Chunks choice(fuzz::text(data, size));
  if (states) {
    check_with(spec, "", log, choice.draw());
    return 0;
  }
  fuzz::accept_input_errors([&] {
    SensorLog sensors(log, spec.evidence);
    EvidenceRow row;
    while (sensors.next(row)) {
    }
  });
  fuzz::accept_input_errors([&] { load_trajectory(log, spec.evidence, 50); });
  fuzz::accept_input_errors([&] { schedule_from_sensors(log, spec); });
  check_with(spec, log, "", choice.draw());
  return 0;
}

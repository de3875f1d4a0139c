#!/usr/bin/env bash
# Firmware in the loop: rebuild the firmware, rerun simavr, and require the
# committed captures to be exactly what the sources produce, and to pass
# their specs with every Para-analyzer state present. Exit 77 (skipped) when
# the AVR tools are not installed.
. "$(dirname "$0")/../lib.sh"
need avr-gcc simavr
root=$src out=$tmp
SERVOSCOPE=$bin "$root/scripts/capture-simavr" "$out"
"$bin" spec "$root/specs/corridor-robot.toml" --c-header | cmp - "$root/firmware/corridor_states.h" || {
  echo "firmware/corridor_states.h is out of date: run scripts/capture-simavr" >&2; exit 1; }
for f in "$out"/*; do
  name=$(basename "$f")
  committed=$root/captures/simavr/$name
  [ "$name" = corridor-trace.txt ] && committed=$root/captures/timer-trace/corridor.txt
  cmp "$f" "$committed" || {
    echo "${committed#$root/} differs from what its sources produce now: run scripts/capture-simavr" >&2; exit 1; }
done
"$bin" check "$out/sweep.vcd" --spec "$root/specs/hobby-servo-180.toml" --junit "$out/sweep.xml" --quiet
grep -q 'failures="0"' "$out/sweep.xml"
# the CI check of the issue: every state present, every rule passing
"$bin" check "$out/corridor.vcd" --spec "$root/specs/corridor-robot.toml" --state-signal PORTD \
  --sensors "$out/corridor-sensors.csv" --junit "$out/corridor.xml" --json "$out/corridor.json"
grep -q 'failures="0"' "$out/corridor.xml"
/usr/bin/python3 - "$out/corridor.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
seen = {s["id"]: s["pulses"] for s in d["states"]}
missing = [i for i in range(1, 13) if seen.get(i, 0) == 0]
assert not missing, f"states never seen in the corridor run: {missing}"
assert d["verdict"] == "pass"
assert "register-mismatch" in d["rules"], "the Timer1 registers were not compared with the pin"
print(f"corridor: {d['count']} pulses, all 12 states present, pass")
PY
# the host build's timer trace: the chip's pin, rebuilt from the register writes, passes too
"$bin" check "$out/corridor-trace.txt" --spec "$root/specs/corridor-robot.toml" --state-signal PORTD \
  --sensors "$out/corridor-sensors.csv" --junit "$out/trace.xml" --quiet
grep -q 'failures="0"' "$out/trace.xml"
# and agrees with simavr's pin within one CPU cycle per pulse, but for the documented artefacts
"$bin" measure "$out/corridor-trace.txt" --pulses --json "$out/trace.json" >/dev/null
"$bin" measure "$out/corridor.vcd" --pulses --json "$out/pin.json" >/dev/null
/usr/bin/python3 "$root/tests/firmware/compare_trace_pin.py" "$out/trace.json" "$out/pin.json" "$out/corridor.vcd"

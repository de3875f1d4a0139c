#!/usr/bin/env bash
# Each firmware fault, built from the same source, must fail with its rule;
# the build without the simulator work-around must fail too (simavr 1.6 keeps
# the first width). Exit 77 (skipped) without the AVR tools.
set -euo pipefail
root=$1 bin=$2
command -v avr-gcc >/dev/null && command -v simavr >/dev/null || { echo "avr-gcc/simavr not installed: skipped"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
FIRMWARE_VARIANTS=1 SERVOSCOPE=$bin "$root/scripts/capture-simavr" "$out" >/dev/null
status=0
expect() {  # variant, rules that must be violated
  local v=$1; shift
  local rc=0
  "$bin" check "$out/corridor-$v.vcd" --spec "$root/specs/corridor-robot.toml" --state-signal PORTD \
    --json "$out/$v.json" --quiet || rc=$?
  [ "$rc" = 1 ] || { echo "FAIL $v: exit status $rc, expected 1" >&2; status=1; return; }
  for rule in "$@"; do
    /usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d["violation_counts"][sys.argv[2]] > 0 else 1)' \
      "$out/$v.json" "$rule" || { echo "FAIL $v: no $rule violation" >&2; status=1; }
  done
  echo "ok   $v: $*"
}
expect unpatched register-mismatch state-width
expect fault-prescaler frame-gap pulse-width
expect fault-state-table state-width pulse-width
expect fault-end-dwell end-dwell
expect fault-timer-stop frame-gap
expect fault-unbuffered period
exit $status

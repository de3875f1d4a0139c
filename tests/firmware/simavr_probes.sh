#!/usr/bin/env bash
# One small probe firmware per simavr 1.6 behaviour the register model
# relies on (firmware/probes/), run under simavr: each pins what simavr draws,
# so that an upgrade that changes it is noticed, and what servoscope makes of
# it. Exit 77 (skipped) without the AVR tools.
. "$(dirname "$0")/../lib.sh"
need avr-gcc simavr
root=$src out=$tmp
spec=$root/specs/hobby-servo-180.toml
status=0

run() {  # name: build firmware/probes/NAME.c for the ATmega328P at 16 MHz, run it, leave $out/NAME.vcd
  local name=$1
  avr-gcc -mmcu=atmega328p -DF_CPU=16000000UL -Os -Wall -Wextra -Werror -I/usr/include/simavr/avr \
    -o "$out/$name.elf" "$root/firmware/probes/$name.c" -Wl,--undefined=_mmcu,--section-start=.mmcu=0x910000
  mkdir -p "$out/$name"
  (cd "$out/$name" && timeout 120 simavr "../$name.elf" >log 2>&1) || { echo "FAIL $name: simavr failed" >&2; status=1; }
  mv "$out/$name/servo.vcd" "$out/$name.vcd"
}
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
expect() {  # name, exit status, python expression on the JSON that must print True, what it shows, check options…
  local name=$1 want=$2 cond=$3 what=$4 rc=0
  shift 4
  "$bin" check "$out/$name.vcd" --spec "$spec" --json "$out/$name.json" --quiet "$@" 2>"$out/$name.err" || rc=$?
  if [ "$rc" != "$want" ]; then echo "FAIL $name $*: exit status $rc, expected $want" >&2; cat "$out/$name.err" >&2; status=1; return; fi
  if [ "$(json "$out/$name.json" "$cond")" != True ]; then echo "FAIL $name $*: not $what" >&2; status=1; return; fi
  echo "ok   $name $*: $what"
}

# OC1A at 1.0 ms and OC1B at 2.0 ms from one Timer1 in mode 14: simavr 1.6
# draws OC1B as the chip does, and each pin is judged against its own
# compare register.
run oc1b_mode14
expect oc1b_mode14 0 'd["register_pin"] == "OC1B" and abs(d["width_s"]["mean"] - 0.002) < 1e-7 and d["violation_counts"]["register-mismatch"] == 0 and "simulator" not in d' \
  "OC1B's 2 ms pass, judged against OCR1B" --signal OC1B
expect oc1b_mode14 0 'd["register_pin"] == "OC1A" and abs(d["width_s"]["mean"] - 0.001) < 1e-7' \
  "OC1A's 1 ms pass, judged against OCR1A" --signal OC1A
# the pin claimed to be OC1A is OC1B: the rule sees 2 ms where OCR1A gives 1 ms
expect oc1b_mode14 1 'd["verdict"] != "pass" and d["simulator"]["register_mismatches"] >= 10' \
  "OC1B taken for OC1A does not pass" --signal OC1B --register-pin OC1A
# two compare outputs traced: not for servoscope to pick one
rc=0; "$bin" check "$out/oc1b_mode14.vcd" --spec "$spec" --quiet 2>"$out/pick.err" || rc=$?
if [ "$rc" = 2 ] && grep -q -- "--signal" "$out/pick.err"; then echo "ok   oc1b_mode14: two compare outputs, --signal asked for"
else echo "FAIL oc1b_mode14: exit status $rc without --signal, expected 2 asking for --signal" >&2; status=1; fi

# Timer2 fast PWM on OC2A (the Arduino-style 8-bit servo timer): drawn as
# the chip does, so the register rule passes; its 61 Hz frame is the
# firmware's own fault, and fails the period rule.
run timer2_fast_oc2a
expect timer2_fast_oc2a 1 'd["register_pin"] == "OC2A" and d["violation_counts"]["register-mismatch"] == 0 and d["violation_counts"]["period"] >= 15 and abs(d["width_s"]["mean"] - 0.001536) < 1e-7 and abs(d["period_s"]["mean"] - 0.016384) < 1e-7' \
  "the register rule passes, the 16.384 ms frame fails the period rule"

# TIMER1_CAPT at TOP in mode 14: the chip raises it every frame, simavr 1.6
# never (the interrupt's counter, traced as CAPTURES, never changes).
run timer1_capt
if /usr/bin/python3 - "$out/timer1_capt.vcd" <<'PY'
import re, sys
ids, rises, captures = {}, 0, set()
for line in open(sys.argv[1]):
    m = re.match(r"\$var \w+ \d+ (\S+) (\S+) \$end", line)
    if m: ids[m.group(1)] = m.group(2)
    m = re.match(r"([01])(\S+)$", line.strip())
    if m and ids.get(m.group(2)) == "OC1A" and m.group(1) == "1": rises += 1
    m = re.match(r"b([01xz]+) (\S+)$", line.strip())
    if m and ids.get(m.group(2)) == "CAPTURES": captures.add(m.group(1))
print(f"OC1A rises {rises}, CAPTURES values {sorted(captures)}")
sys.exit(0 if rises >= 9 and captures <= {"xxxxxxxx", "00000000"} else 1)
PY
then echo "ok   timer1_capt: OC1A draws its frames, TIMER1_CAPT is never raised (simavr 1.6)"
else echo "FAIL timer1_capt: TIMER1_CAPT was raised, or OC1A not drawn: simavr changed (docs/simavr.md)" >&2; status=1; fi
exit $status

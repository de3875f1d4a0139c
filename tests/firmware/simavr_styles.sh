#!/usr/bin/env bash
# Servo firmware written the ways other people write it (firmware/styles/),
# run unchanged under simavr: each verdict must be right for the right
# reason. Exit 77 (skipped) without the AVR tools.
. "$(dirname "$0")/../lib.sh"
need avr-gcc simavr
root=$src out=$tmp
spec=$root/specs/hobby-servo-180.toml
status=0

run() {  # name [mcu f_cpu]: build firmware/styles/NAME.c, run it, leave $out/NAME.vcd and .elf
  local name=$1 mcu=${2:-atmega328p} f_cpu=${3:-16000000UL}
  avr-gcc -mmcu="$mcu" -DF_CPU="$f_cpu" -Os -Wall -Wextra -Werror -I/usr/include/simavr/avr \
    -ffunction-sections -fdata-sections -o "$out/$name.elf" "$root/firmware/styles/$name.c" \
    -Wl,--relax,--gc-sections -Wl,--undefined=_mmcu,--section-start=.mmcu=0x910000
  mkdir -p "$out/$name"
  (cd "$out/$name" && timeout 120 simavr "../$name.elf" >log 2>&1) || { echo "FAIL $name: simavr failed" >&2; status=1; }
  mv "$out/$name/servo.vcd" "$out/$name.vcd"
}
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
expect() {  # name, exit status, python expression on the JSON that must print True, what it shows
  local name=$1 want=$2 cond=$3 what=$4 rc=0
  shift 4
  "$bin" check "$out/$name.vcd" --spec "$spec" --json "$out/$name.json" --quiet "$@" || rc=$?
  if [ "$rc" != "$want" ]; then echo "FAIL $name: exit status $rc, expected $want" >&2; status=1; return; fi
  if [ "$(json "$out/$name.json" "$cond")" != True ]; then echo "FAIL $name: not $what" >&2; status=1; return; fi
  echo "ok   $name $*: $what"
}

# Software PWM on PB5 from a Timer1 CTC interrupt, COM1A = 00: a correct
# firmware, which the register rule once failed on all 75 pulses.
run soft_pwm
expect soft_pwm 0 '"register-mismatch" in d["not_judged"] and "not named for a compare output" in d["not_judged"]["register-mismatch"] and d["count"] == 75' \
  "a pass, register-mismatch not judged (not a compare output)"
expect soft_pwm 0 '"COM1A is 00" in d["not_judged"]["register-mismatch"]' \
  "a pass, register-mismatch not judged (COM1A = 00)" --register-pin OC1A
expect soft_pwm 0 '"port B pin 5 of the atmega328p" in d["not_judged"]["register-mismatch"]' \
  "a pass, register-mismatch not judged (the ELF says PB5)" --elf "$out/soft_pwm.elf"

# Mode 14 with ICR1 written after the clock starts: the chip draws 1.5 ms
# every 20 ms, simavr 1.6 nothing. Once a plain pass (only frame-gap failed).
run mode14_icr_late
expect mode14_icr_late 1 'd["verdict"] == "uncertain" and d["simulator"]["pulses"] == 0 and "ICR1 (TOP) was written after" in d["simulator"]["cause"] and d["count"] >= 20 and sum(d["violation_counts"].values()) == 0' \
  "uncertain: judged on the chip's pin (it passes), the ICR1 artefact named once"
# Mode 14 with OCR1A rewritten while the clock runs: simavr keeps the first
# width (1.5 ms) for good, the chip moves to 1.0 and 2.0 ms. Once a
# register-mismatch violation for every moved frame, and no word why.
run mode14_ocr_late
expect mode14_ocr_late 1 'd["verdict"] == "uncertain" and "OCR1A was written while Timer1 ran in mode 14" in d["simulator"]["cause"] and abs(d["width_s"]["min"] - 0.001) < 1e-6 and abs(d["width_s"]["max"] - 0.002) < 1e-6 and sum(d["violation_counts"].values()) == 0' \
  "uncertain: the chip's pin (1.0 to 2.0 ms) passes, the OCR1A artefact named once"

# Phase-correct mode 10: simavr 1.6 draws nothing; the chip a 1.5 ms pulse
# centred on each BOTTOM of a 20 ms frame.
run mode10
expect mode10 1 'd["verdict"] == "uncertain" and "phase-correct mode 10" in d["simulator"]["cause"] and d["simulator"]["pulses"] == 0 and d["count"] >= 20 and abs(d["width_s"]["mean"] - 0.0015) < 1e-6 and sum(d["violation_counts"].values()) == 0' \
  "uncertain: the chip's pin passes, mode 10 named as not drawn"

# An ATmega8 at 8 MHz with a Timer2 servo on OC2 (CTC, toggled, the
# interrupt loading each half): the VCD does not say the clock, the ELF does.
run atmega8_8mhz atmega8 8000000UL
expect atmega8_8mhz 0 'd["register_clock_hz"] == 8e6 and d["register_pin"] == "OC2" and d["count"] >= 20 and abs(d["width_s"]["mean"] - 0.001536) < 2e-6 and "simulator" not in d' \
  "a pass at the ELF's 8 MHz, OC2 judged against Timer2" --elf "$out/atmega8_8mhz.elf"
expect atmega8_8mhz 1 'any("the MCU clock is probably 8 MHz" in w["message"] for w in d["warnings"])' \
  "a failure at the default 16 MHz, with the clock named"
exit $status

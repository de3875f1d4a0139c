#!/usr/bin/env bash
# RP2040 firmware in the loop: arm-none-eabi-gcc builds the corridor
# controller for the RP2040 (firmware/rp2040/corridor_rp2040.c: the same
# corridor_control.h and state table as the AVR build, bare metal), rp2040js
# runs it (emulators/rp2040.mjs, pinned by emulators/package-lock.json), and
# servoscope checks the VCD as it checks the AVR corridor: every state's
# width, para-state against the scenario's sensor log. Truth from outside
# the tool: the widths are the state table's ticks × 0.5 µs (DIV 62 + 8/16
# at 125 MHz), the period (TOP + 1) × 0.5 µs = 20 ms. The fault fails as
# the AVR one does; the phase-correct build's empty pin never passes; the
# emulator's artefacts are pinned (docs/rp2040js.md); the CI job users copy
# (ci/rp2040-check) passes.
# Exit 77 (skipped) without the Arm toolchain, node, or the npm packages.
. "$(dirname "$0")/../lib.sh"
need arm-none-eabi-gcc node
[ -d "$src/emulators/node_modules/rp2040js" ] || { echo "rp2040js is not installed (scripts/bootstrap: npm ci in emulators/): skipped"; exit 77; }
spec=$src/specs/corridor-robot.toml
"$bin" spec "$spec" --c-header | cmp - "$src/firmware/corridor_states.h" || fail "firmware/corridor_states.h is out of date"
build_run() {  # name flags…: $tmp/name.vcd
  local name=$1
  shift
  arm-none-eabi-gcc -mcpu=cortex-m0plus -mthumb -Os -Wall -Wextra -Werror -ffreestanding -nostartfiles -nostdlib \
    -I"$src/firmware" -I"$src/include" -I"$src/firmware/rp2040" -T "$src/firmware/rp2040/rp2040.ld" "$@" \
    -o "$tmp/$name.elf" "$src/firmware/rp2040/corridor_rp2040.c" -lgcc || fail "$name: arm-none-eabi-gcc failed"
  node "$src/emulators/rp2040.mjs" "$tmp/$name.elf" -o "$tmp/$name.vcd" --duration 10s --gpio 0,2,3,4,5 2>"$tmp/$name.log" ||
    fail "$name: rp2040js failed: $(cat "$tmp/$name.log")"
}
check() {  # name: exit status in $tmp/name.rc, JSON in $tmp/name.json
  set +e
  "$bin" check "$tmp/$1.vcd" --spec "$spec" --signal GPIO0 --state-signal GPIO2,GPIO3,GPIO4,GPIO5 \
    --sensors "$src/captures/simavr/corridor-sensors.csv" --json "$tmp/$1.json" >"$tmp/$1.txt" 2>&1
  echo $? >"$tmp/$1.rc"
  set -e
}
build_run corridor
build_run fault-state-table -DFAULT_STATE_TABLE
build_run phase-correct -DPH_CORRECT
for n in corridor fault-state-table phase-correct; do check "$n"; done

grep -q "to the core waiting with nothing left to wake it" "$tmp/corridor.log" || fail "the run did not end with the firmware: $(cat "$tmp/corridor.log")"
[ "$(cat "$tmp/corridor.rc")" = 0 ] || { cat "$tmp/corridor.txt" >&2; fail "the RP2040 corridor does not pass"; }
/usr/bin/python3 - "$tmp/corridor.json" "$src/firmware/corridor_states.h" <<'PY' || fail "the RP2040 corridor's figures are not the firmware's arithmetic"
import json, re, sys
r = json.load(open(sys.argv[1]))
table = [int(x) for x in re.findall(r"^\s*(\d+), /\*", open(sys.argv[2]).read(), re.M)]
assert r["verdict"] == "pass" and "para-state" in r["rules"], r["rules"]
# every state judged, each width exactly its table entry at 0.5 µs a tick
states = {s["id"]: s for s in r["states"]}
for sid in range(1, 13):
    s = states[sid]
    assert s["judged"] > 0, (sid, s)
    want = table[sid] * 0.5e-6
    assert abs(s["width_s"]["min"] - want) < 1e-12 and abs(s["width_s"]["max"] - want) < 1e-12, (sid, s["width_s"], want)
# (TOP + 1) × DIV / clk_sys = 40000 × 62.5 / 125 MHz, every period
assert abs(r["period_s"]["min"] - 0.020) < 1e-12 and abs(r["period_s"]["max"] - 0.020) < 1e-12, r["period_s"]
PY
# the fault: state 5's 2.2 ms fails its state and the manufacturer's limit, as on the AVR
[ "$(cat "$tmp/fault-state-table.rc")" = 1 ] || { cat "$tmp/fault-state-table.txt" >&2; fail "the state-table fault passes"; }
/usr/bin/python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
c = r['violation_counts']
assert c['pulse-width'] > 0 and c['state-width'] > 0, c
# every pulse-width violation is state 5's 2.2 ms (one in state 1: the frame its change reaches the pin)
widths = {round(v['measured'], 9) for v in r['violations'] if v['rule'] == 'pulse-width'}
assert widths == {0.0022}, widths" "$tmp/fault-state-table.json" || fail "the state-table fault fails for the wrong reason"
# phase-correct: rp2040js never raises the pin; an empty pin is never a pass
[ "$(cat "$tmp/phase-correct.rc")" = 1 ] && grep -q "holds no complete pulse" "$tmp/phase-correct.txt" ||
  { cat "$tmp/phase-correct.txt" >&2; fail "the phase-correct build's empty pin was not refused"; }

# The emulator's artefacts, pinned from its own trace:
/usr/bin/python3 - "$tmp/corridor.vcd" "$tmp/phase-correct.vcd" <<'PY' || fail "rp2040js's artefacts are not what docs/rp2040js.md says"
import sys
def read(path):
    ids, t, ev = {}, 0, []
    for l in open(path):
        if l.startswith('$var'):
            p = l.split(); ids[p[3]] = p[4]
        elif l.startswith('#'): t = int(l[1:])
        elif l[0] in '01z' and len(l.strip()) > 1 and t > 0: ev.append((t, ids[l[1:].strip()], l[0]))
        elif l.startswith('b') and t > 0:
            v, i = l[1:].split(); ev.append((t, ids[i], int(v, 2)))
    return ev
ev = read(sys.argv[1])
enable = next(t for t, n, v in ev if n == 'PWM_CH0_CSR' and v & 1)
first_rise = next(t for t, n, v in ev if n == 'GPIO0' and v == '1')
# 1. the pin stays low for the whole first period after the enable (the
#    chip raises it at once, the counter at 0 below CC): first rise 20 ms on
assert first_rise - enable == 20_000_000, (enable, first_rise)
# 2. phase-correct: the pin never rises, and the wrap (INTR) comes every
#    TOP + 1 ticks, 10 ms, where the datasheet's period is 2 (TOP + 1)
pc = read(sys.argv[2])
assert not any(n == 'GPIO0' and v == '1' for t, n, v in pc)
intr = [t for t, n, v in pc if n == 'PWM_INTR']
gaps = [b - a for a, b in zip(intr, intr[1:])]
assert len(intr) > 100 and all(abs(g - 10_000_000) < 2_000 for g in gaps), (len(intr), min(gaps), max(gaps))
print(f"first rise {(first_rise - enable) / 1e6:.3f} ms after the enable; phase-correct wraps every {sum(gaps) / len(gaps) / 1e6:.3f} ms")
PY
# the CI job users copy (ci/rp2040-check) passes, with its JUnit; its run of
# the same image is the same VCD, byte for byte, but for the image's name
# in the $comment: deterministic
(cd "$src" && SERVOSCOPE=$bin ci/rp2040-check "$tmp/ci" >"$tmp/ci.log" 2>&1) || { cat "$tmp/ci.log" >&2; fail "ci/rp2040-check fails"; }
grep -q 'failures="0"' "$tmp/ci/corridor_rp2040.xml" || fail "ci/rp2040-check's JUnit reports failures"
cmp <(tail -n +2 "$tmp/corridor.vcd") <(tail -n +2 "$tmp/ci/corridor_rp2040.vcd") || fail "two runs of one image differ"
echo "rp2040: the corridor passes with its 12 states at the table's widths, the fault fails in state 5, the phase-correct pin is refused"

#!/usr/bin/env bash
# RP2040 firmware in the loop: arm-none-eabi-gcc builds the corridor
# controller for the RP2040 (firmware/rp2040/corridor_rp2040.c: the same
# corridor_control.h and state table as the AVR build, bare metal), rp2040js
# runs it (emulators/rp2040.mjs, pinned by emulators/package-lock.json), and
# servoscope checks the VCD as it checks the AVR corridor: every state's
# width, para-state against the scenario's sensor log, and register-mismatch
# against the PWM slice rebuilt from the traced PWM_* writes. Truth from
# outside the tool: the widths are the state table's ticks × 0.5 µs (DIV
# 62 + 8/16 at 125 MHz), the period (TOP + 1) × 0.5 µs = 20 ms, and the
# emulator's own trace (where it enabled the slice, where the pin rose). The
# faults fail as the AVR's do; the emulator's artefacts are pinned
# (docs/rp2040js.md), named in the verdict, and never make a pass; the CI job
# users copy (ci/rp2040-check) passes.
# Exit 77 (skipped) without the Arm toolchain, node, or the npm packages.
. "$(dirname "$0")/../lib.sh"
need arm-none-eabi-gcc node
[ -d "$src/emulators/node_modules/rp2040js" ] || { echo "rp2040js is not installed (scripts/bootstrap: npm ci in emulators/): skipped"; exit 77; }
spec=$src/specs/corridor-robot.toml
"$bin" spec "$spec" --c-header | cmp - "$src/firmware/corridor_states.h" || fail "firmware/corridor_states.h is out of date"
build_run() {  # name duration flags…: $tmp/name.vcd
  local name=$1 duration=$2
  shift 2
  arm-none-eabi-gcc -mcpu=cortex-m0plus -mthumb -Os -Wall -Wextra -Werror -ffreestanding -nostartfiles -nostdlib \
    -I"$src/firmware" -I"$src/include" -I"$src/firmware/rp2040" -T "$src/firmware/rp2040/rp2040.ld" "$@" \
    -o "$tmp/$name.elf" "$src/firmware/rp2040/corridor_rp2040.c" -lgcc || fail "$name: arm-none-eabi-gcc failed"
  node "$src/emulators/rp2040.mjs" "$tmp/$name.elf" -o "$tmp/$name.vcd" --duration "$duration" --gpio 0,2,3,4,5 2>"$tmp/$name.log" ||
    fail "$name: rp2040js failed: $(cat "$tmp/$name.log")"
}
check() {  # name [flags…]: exit status in $tmp/name.rc, JSON in $tmp/name.json
  local name=$1
  shift
  set +e
  "$bin" check "$tmp/$name.vcd" --spec "$spec" --signal GPIO0 --state-signal GPIO2,GPIO3,GPIO4,GPIO5 \
    --sensors "$src/captures/simavr/corridor-sensors.csv" --json "$tmp/$name.json" "$@" >"$tmp/$name.txt" 2>&1
  echo $? >"$tmp/$name.rc"
  set -e
}
# name, duration, flags: as many runs at a time as there are cores (each is
# one node process; one after another they made this the suite's longest test)
runs=(
  "corridor 10s"
  "fault-state-table 2s -DFAULT_STATE_TABLE"  # (state 5 comes at 0.9 s)
  "phase-correct 10s -DPH_CORRECT"
  "from-zero 2s -DFROM_ZERO"
  "first-frame 1s -DFROM_ZERO -DFAULT_FIRST_FRAME"
  "stopped 1s -DFAULT_STOPPED_SLICE"
  "divider 1s -DFAULT_DIVIDER"
  "midframe 2s -DMIDFRAME_CC"
)
pids=()
for run in "${runs[@]}"; do
  # shellcheck disable=SC2086  # the words of a run are its arguments
  build_run $run &
  pids+=($!)
  if [ "${#pids[@]}" -ge "$(nproc)" ]; then wait "${pids[0]}" || fail "an emulator run failed (above)"; pids=("${pids[@]:1}"); fi
done
for p in "${pids[@]}"; do wait "$p" || fail "an emulator run failed (above)"; done
for n in corridor fault-state-table phase-correct from-zero first-frame stopped divider midframe; do check "$n"; done
cp "$tmp/corridor.vcd" "$tmp/corridor-chip.vcd" && check corridor-chip --chip-pin  # the same VCD, judged on the chip's pin

grep -q "to the core waiting with nothing left to wake it" "$tmp/corridor.log" || fail "the run did not end with the firmware: $(cat "$tmp/corridor.log")"
[ "$(cat "$tmp/corridor.rc")" = 0 ] || { cat "$tmp/corridor.txt" >&2; fail "the RP2040 corridor does not pass"; }
/usr/bin/python3 - "$tmp/corridor.json" "$src/firmware/corridor_states.h" "$tmp/corridor-chip.json" <<'PY' || fail "the RP2040 corridor's figures are not the firmware's arithmetic"
import json, re, sys
table = [int(x) for x in re.findall(r"^\s*(\d+), /\*", open(sys.argv[2]).read(), re.M)]
for path, exact in ((sys.argv[1], 1e-12), (sys.argv[3], 8.001e-9)):
    r = json.load(open(path))
    assert r["verdict"] == "pass" and "para-state" in r["rules"], (path, r["rules"])
    # every state judged, each width its table entry at 0.5 µs a tick: exactly
    # on rp2040js's pin; on the chip's, within the cycle (8 ns) of the
    # fractional divider's 62/63-cycle counts
    states = {s["id"]: s for s in r["states"]}
    for sid in range(1, 13):
        s = states[sid]
        assert s["judged"] > 0, (sid, s)
        want = table[sid] * 0.5e-6
        assert abs(s["width_s"]["min"] - want) < exact and abs(s["width_s"]["max"] - want) < exact, (path, sid, s["width_s"], want)
    # (TOP + 1) × DIV / clk_sys = 40000 × 62.5 / 125 MHz, every period
    assert abs(r["period_s"]["min"] - 0.020) < exact and abs(r["period_s"]["max"] - 0.020) < exact, r["period_s"]
r = json.load(open(sys.argv[1]))
# the emulator's pin follows the rebuilt slice, pulse for pulse
assert "register-mismatch" in r["rules"] and r["violation_counts"]["register-mismatch"] == 0 and r["register_pin"] == "PWM0A", (r["rules"], r.get("register_pin"))
PY
# the state-table fault: state 5's 2.2 ms fails its state and the manufacturer's limit, as on the AVR
[ "$(cat "$tmp/fault-state-table.rc")" = 1 ] || { cat "$tmp/fault-state-table.txt" >&2; fail "the state-table fault passes"; }
/usr/bin/python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
c = r['violation_counts']
assert c['pulse-width'] > 0 and c['state-width'] > 0 and 'register-mismatch' in r['rules'] and c['register-mismatch'] == 0, (c, r['rules'])
# every pulse-width violation is state 5's 2.2 ms (one in state 1: the frame its change reaches the pin)
widths = {round(v['measured'], 9) for v in r['violations'] if v['rule'] == 'pulse-width'}
assert widths == {0.0022}, widths" "$tmp/fault-state-table.json" || fail "the state-table fault fails for the wrong reason"
# a wrong divider (DIV 125: 1 µs counts for a 0.5 µs table) doubles every width and period; the emulator agrees with the slice
[ "$(cat "$tmp/divider.rc")" = 1 ] || { cat "$tmp/divider.txt" >&2; fail "the divider fault passes"; }
/usr/bin/python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
c = r['violation_counts']
assert c['pulse-width'] > 0 and c['period'] > 0 and 'register-mismatch' in r['rules'] and c['register-mismatch'] == 0, (c, r['rules'])
assert abs(r['period_s']['min'] - 0.040) < 1e-12 and abs(r['period_s']['max'] - 0.040) < 1e-12, r['period_s']  # 40000 × 125 / 125 MHz
assert abs(r['width_s']['min'] - 2 * 1.5e-3) < 1e-12, r['width_s']  # state 0 and 1's 3000 ticks, at 1 µs" "$tmp/divider.json" ||
  fail "the divider fault fails for the wrong reason"
# a stopped slice holds its pin where it was, high just past a wrap: the frames stop
[ "$(cat "$tmp/stopped.rc")" = 1 ] || { cat "$tmp/stopped.txt" >&2; fail "the stopped slice passes"; }
/usr/bin/python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
c = r['violation_counts']
assert c['frame-gap'] == 1 and 'register-mismatch' in r['rules'] and c['register-mismatch'] == 0, (c, r['rules'])
gap = next(v for v in r['violations'] if v['rule'] == 'frame-gap')
ids, t, ev = {}, 0, []
for l in open(sys.argv[2]):
    if l.startswith('\$var'): p = l.split(); ids[p[3]] = p[4]
    elif l.startswith('#'): t = int(l[1:])
    elif l[0] in '01' and len(l.strip()) > 1: ev.append((t, ids[l[1:].strip()], l[0]))
    elif l.startswith('b'): v, i = l[1:].split(); ev.append((t, ids[i], int(v, 2)))
pin = [(t, v) for t, n, v in ev if n == 'GPIO0']
stop = [t for t, n, v in ev if n == 'PWM_CH0_CSR' and t > 0 and v == 0]
# the trace: the slice stopped just after a rise, and the pin held high to the end
assert pin[-1][1] == '1' and len(stop) == 1 and 0 < stop[0] - pin[-1][0] < 1000, (pin[-3:], stop)
# servoscope: the gap runs to the capture's end, from no later than that rise
assert abs(gap['at_s'] + gap['measured'] - r['end_s']) < 1e-9 and gap['at_s'] <= pin[-1][0] * 1e-9, (gap, r['end_s'])" "$tmp/stopped.json" "$tmp/stopped.vcd" ||
  fail "the stopped slice fails for the wrong reason"
# a width written mid-frame is latched at the wrap (every RP2040 slice
# latches CC): no fault, on the chip or the emulator
[ "$(cat "$tmp/midframe.rc")" = 0 ] || { cat "$tmp/midframe.txt" >&2; fail "the mid-frame CC write does not pass"; }

# The emulator's artefacts, pinned from its own trace, and what servoscope
# makes of them: named, UNCERTAIN: simulator, the rules judged on the chip's
# pin, which shows a fault the emulator's pin hides.
/usr/bin/python3 - "$tmp" "$src/firmware/corridor_states.h" <<'PY' || fail "rp2040js's artefacts are not what docs/rp2040js.md says, or servoscope misjudges them"
import json, re, sys
tmp = sys.argv[1]
table = [int(x) for x in re.findall(r"^\s*(\d+), /\*", open(sys.argv[2]).read(), re.M)]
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
def result(name):
    return json.load(open(f"{tmp}/{name}.json")), int(open(f"{tmp}/{name}.rc").read())
def enable_and_first_rise(name):
    ev = read(f"{tmp}/{name}.vcd")
    return next(t for t, n, v in ev if n == 'PWM_CH0_CSR' and v & 1), next(t for t, n, v in ev if n == 'GPIO0' and v == '1')

# 1. From CTR = 0, the pin stays low for the whole first period after the
#    enable (the chip raises it at once, the counter 0 below CC): the first
#    rise 20 ms on. Started at TOP (the corridor firmware), one count in.
enable, rise = enable_and_first_rise("from-zero")
assert rise - enable == 20_000_000, (enable, rise)
enable, rise = enable_and_first_rise("corridor")
assert 0 < rise - enable <= 1_000, (enable, rise)
r, rc = result("from-zero")
assert r["verdict"] == "uncertain" and rc == 1, r["verdict"]
sim = r["simulator"]
assert sim["register_mismatches"] == 1 and "first period" in sim["cause"] and "rp2040js" in sim["cause"], sim
assert sum(r["violation_counts"].values()) == 0, r["violation_counts"]  # the chip's pin: no period, no frame-gap fault
assert r["count"] == sim["pulses"] + 1, (r["count"], sim["pulses"])  # the pulse the emulator left out

# 2. The fault only the chip's pin shows: 2.4 ms in the first frame,
#    corrected at the first wrap. The emulator's pin never draws it.
enable, rise = enable_and_first_rise("first-frame")
assert rise - enable == 20_000_000, (enable, rise)
r, rc = result("first-frame")
assert r["verdict"] == "fail" and rc == 1, r["verdict"]
pw = [v for v in r["violations"] if v["rule"] == "pulse-width"]
assert len(pw) == 1 and abs(pw[0]["measured"] - 4800 * 0.5e-6) < 8.001e-9, pw  # 4800 ticks × 0.5 µs
assert abs(pw[0]["at_s"] - enable * 1e-9) < 1e-6, (pw[0]["at_s"], enable)  # at the enable, where no pin rose

# 3. Phase-correct: the pin never rises, and the wrap interrupt comes every
#    TOP + 1 counts, 10 ms, where the datasheet's period is 2 (TOP + 1).
pc = read(f"{tmp}/phase-correct.vcd")
assert not any(n == 'GPIO0' and v == '1' for t, n, v in pc)
intr = [t for t, n, v in pc if n == 'PWM_INTR']
gaps = [b - a for a, b in zip(intr, intr[1:])]
assert len(intr) > 100 and all(abs(g - 10_000_000) < 2_000 for g in gaps), (len(intr), min(gaps), max(gaps))
r, rc = result("phase-correct")
assert r["verdict"] != "pass" and rc == 1, r["verdict"]
cause = r["simulator"]["cause"]
assert "phase-correct" in cause and "never raises the pin" in cause and "twice as fast" in cause, cause
assert r["simulator"]["pulses"] == 0 and r["count"] > 100, (r["simulator"], r["count"])
# the chip's pulses are whole from the first (the counter started at TOP),
# 2 CC counts each: 2 ⌊ticks / 2⌋ × 0.5 µs, or, where CC changes at the
# 0 → 0 step in the pulse's middle, the old half and the new
halves = {t // 2 for t in table[1:]}
w = r["width_s"]
assert min(halves) * 2 * 0.5e-6 - 8.001e-9 <= w["min"] and w["max"] <= max(halves) * 2 * 0.5e-6 + 8.001e-9, w
print(f"first period: the emulator's pin rises 20 ms after the enable; phase-correct wraps every {sum(gaps) / len(gaps) / 1e6:.3f} ms")
PY
# the CI job users copy (ci/rp2040-check) passes, with its JUnit; its run of
# the same image is the same VCD, byte for byte, but for the image's name
# in the $comment: deterministic
(cd "$src" && SERVOSCOPE=$bin ci/rp2040-check "$tmp/ci" >"$tmp/ci.log" 2>&1) || { cat "$tmp/ci.log" >&2; fail "ci/rp2040-check fails"; }
grep -q 'failures="0"' "$tmp/ci/corridor_rp2040.xml" || fail "ci/rp2040-check's JUnit reports failures"
cmp <(tail -n +2 "$tmp/corridor.vcd") <(tail -n +2 "$tmp/ci/corridor_rp2040.vcd") || fail "two runs of one image differ"
echo "rp2040: the corridor passes with its 12 states at the table's widths and its pin follows the slice; the faults fail; the artefacts are named and judged on the chip's pin"

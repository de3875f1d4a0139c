#!/usr/bin/env bash
# servoscope diff on real firmware: the corridor controller built twice as
# it is, and once with state 5's table entry moved by 16 Timer1 ticks (8 µs
# at 16 MHz / 8). The two builds as they are give no regression; the moved
# entry is a regression of state 5 only, its mean moved by 8 µs to within
# one CPU cycle (62.5 ns) — the firmware's own arithmetic, not servoscope's.
# The earlier run may be the JSON of its check, as CI keeps it.
#   simavr_diff.sh SRC BINARY
. "$(dirname "$0")/../lib.sh"
need avr-gcc simavr
spec=$src/specs/corridor-robot.toml
states=(--state-signal PORTD)

SERVOSCOPE=$bin "$src/scripts/capture-simavr" "$tmp/a" >/dev/null
SERVOSCOPE=$bin FIRMWARE_EXTRA="corridor-shift5 firmware/corridor.c -DSIMAVR_TIMER1_WORKAROUND -DTABLE_SHIFT_STATE=5 -DTABLE_SHIFT_TICKS=16" \
  "$src/scripts/capture-simavr" "$tmp/b" >/dev/null

# the same build twice: no regression, every shift zero
"$bin" diff "$tmp/a/corridor.vcd" "$tmp/b/corridor.vcd" --spec "$spec" "${states[@]}" --json "$tmp/same.json" >/dev/null ||
  fail "two builds of the same firmware were reported as a regression"

# the base as check's JSON, the new run as a capture: state 5 only
"$bin" check "$tmp/a/corridor.vcd" --spec "$spec" "${states[@]}" --json "$tmp/base.json" >/dev/null
status=0
"$bin" diff "$tmp/base.json" "$tmp/b/corridor-shift5.vcd" --spec "$spec" "${states[@]}" --json "$tmp/moved.json" \
  --junit "$tmp/moved.xml" >"$tmp/moved.txt" || status=$?
[ "$status" = 1 ] || { cat "$tmp/moved.txt" >&2; fail "the moved table entry gave exit status $status, not 1"; }
grep -q "REGRESSION: logic.OC1A: state 5 QV→⊤ mean width: moved +" "$tmp/moved.txt" || { cat "$tmp/moved.txt" >&2; fail "no state 5 regression in the text"; }

/usr/bin/python3 - "$tmp/same.json" "$tmp/moved.json" <<'PY' || fail "the diff's figures"
import json, sys
same, moved = (json.load(open(p)) for p in sys.argv[1:3])
assert not same["regression"], same
for c in same["signals"][0]["changes"]:
    if "shift_s" in c and c["shift_s"] is not None:
        assert c["shift_s"] == 0, c
sig = moved["signals"][0]
assert moved["regression"] and sig["regression"]
bad = [c for c in sig["changes"] if c["regression"]]
assert bad and all(c["scope"].startswith("state 5 ") for c in bad), bad
mean = next(c for c in bad if c["figure"] == "mean width")
# 16 ticks of 0.5 µs: 8 µs, to within one CPU cycle at 16 MHz
assert abs(mean["shift_s"] - 8e-6) <= 62.5e-9, mean
others = [c for c in sig["changes"] if c["scope"].startswith("state ") and not c["scope"].startswith("state 5 ")
          and c["figure"] == "mean width"]
assert others and all(abs(c["shift_s"]) < 1e-7 for c in others), others
print(f"state 5 moved {mean['shift_s'] * 1e6:.4f} µs; {len(others)} other states within 0.1 µs")
PY
grep -q 'failures="[1-9]' "$tmp/moved.xml" || fail "the JUnit of the regression has no failure"
# the two captures' width timelines overlaid: both series drawn
if command -v gnuplot >/dev/null; then
  "$bin" diff "$tmp/a/corridor.vcd" "$tmp/b/corridor-shift5.vcd" --spec "$spec" "${states[@]}" --plot "$tmp/overlay.svg" \
    --quiet || [ $? = 1 ] || fail "diff --plot"
  grep -q "base: $tmp/a/corridor.vcd" "$tmp/overlay.svg" && grep -q "new: $tmp/b/corridor-shift5.vcd" "$tmp/overlay.svg" ||
    fail "the overlay does not name both runs"
  [ "$(grep -c '<path' "$tmp/overlay.svg")" -gt 10 ] || fail "the overlay draws nothing"
fi
echo "servoscope diff: same build no regression; state 5 moved by 8 µs is state 5's regression only"

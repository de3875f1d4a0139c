#!/usr/bin/env bash
# The closed corridor loop (docs/corridor.md): scripts/corridor runs the
# corridor firmware under libsimavr in each world of worlds/, and
# `servoscope check --world` judges the track. Expected outcomes: the
# straight corridor passes; the bend reaches its goal and fails `reach`
# once (the horn model: one state held 59 ms where the turn needs 243 ms);
# the obstacle makes the robot swerve into the far wall (collision); the
# narrow turn cannot be made by this robot at all (its turning circle is
# wider than the corridor: collision). Then the rules on a hand-made track
# whose figures are plain arithmetic, determinism, and bad input.
# The same four worlds with the AX-12A bus firmware.
# Exit 77 (skipped) without the AVR tools or the loop.
. "$(dirname "$0")/../lib.sh"
need avr-gcc
build=$(dirname "$bin")
[ -x "$build/servoscope-corridor" ] || { echo "servoscope-corridor was not built (no libsimavr-dev): skipped"; exit 77; }
spec=$src/specs/corridor-robot.toml
run() {  # world: $tmp/world.vcd, and the check's text and exit status
  SERVOSCOPE_BUILD=$build "$src/scripts/corridor" "$src/worlds/$1.toml" -o "$tmp/$1.vcd" 2>"$tmp/$1.loop" ||
    fail "$1: the loop failed: $(cat "$tmp/$1.loop")"
  set +e
  "$bin" check "$tmp/$1.vcd" --spec "$spec" --state-signal PORTD --world "$src/worlds/$1.toml" --json "$tmp/$1.json" \
    >"$tmp/$1.txt" 2>&1
  echo $? >"$tmp/$1.rc"
  set -e
}
expect() {  # world status rule-that-fails…
  local w=$1 rc=$2
  shift 2
  [ "$(cat "$tmp/$w.rc")" = "$rc" ] || { cat "$tmp/$w.txt" >&2; fail "$w: exit $(cat "$tmp/$w.rc"), expected $rc"; }
  local failing
  failing=$(/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(' '.join(sorted(k for k,v in d['violation_counts'].items() if v)))" "$tmp/$w.json")
  [ "$failing" = "$*" ] || { cat "$tmp/$w.txt" >&2; fail "$w: failing rules '$failing', expected '$*'"; }
}
for w in straight bend obstacle narrow; do run "$w"; done
expect straight 0
expect bend 1 reach
expect obstacle 1 collision
expect narrow 1 collision
grep -q "passed the goal x = 9.5 m" "$tmp/straight.txt" || fail "straight: the goal is not reported"
# one pose a 1 ms physics step, from 0 to where the loop stopped: each once,
# however the state's changes fall among them
/usr/bin/python3 -c "
import json, sys
t = json.load(open(sys.argv[1]))['track']
assert t['poses'] == round(t['to_s'] * 1000) + 1, (t['poses'], t['to_s'])" "$tmp/straight.json" || fail "straight: not one pose a step"
grep -q "the robot passed the goal" "$tmp/straight.loop" || fail "straight: the loop did not stop at the goal"
grep -q "the bicycle model's prediction, not a measurement" "$tmp/straight.txt" || fail "the track is not said to be predicted"
# a collision stops the run short of the goal: progress cannot be told
grep -q "progress *not judged: the track ends" "$tmp/narrow.txt" || fail "narrow: progress should be not judged"
# the narrow turn: the robot meets the far wall of the turn (x = 3.225 m) with its footprint
/usr/bin/python3 - "$tmp/narrow.json" <<'PY' || fail "narrow: the collision is not at the turn's far wall"
import json, sys
v = [v for v in json.load(open(sys.argv[1]))['violations'] if v['rule'] == 'collision'][0]
x, y = v['where_m']
assert abs(x + 0.12 - 3.225) < 0.002 and v['world_line'] == 36, v
PY

# The same loop with the AX-12A on its bus: the firmware's Goal Position
# writes (UDR0) move the horn at the AX-12A's 354°/s. The same outcomes as
# the hobby servo's: the straight corridor passes; the narrow turn fails
# collision; the obstacle collision (and reach, three times: the AX-12A is
# slower than the SG90's 600°/s); the bend reach once.
bus_spec=$src/specs/corridor-dynamixel.toml
for w in straight bend obstacle narrow; do
  SERVOSCOPE_BUILD=$build "$src/scripts/corridor" "$src/worlds/$w.toml" -o "$tmp/dx-$w.vcd" --firmware dynamixel 2>"$tmp/dx-$w.loop" ||
    fail "$w on the bus: the loop failed: $(cat "$tmp/dx-$w.loop")"
  grep -q "goal positions" "$tmp/dx-$w.loop" || fail "$w on the bus: no goal positions: $(cat "$tmp/dx-$w.loop")"
  set +e
  "$bin" check "$tmp/dx-$w.vcd" --spec "$bus_spec" --signal UDR0 --state-signal PORTD --world "$src/worlds/$w.toml" \
    --json "$tmp/dx-$w.json" >"$tmp/dx-$w.txt" 2>&1
  echo $? >"$tmp/dx-$w.rc"
  set -e
done
bus_expect() {  # world status failing-rules (the bus's, then the track's as track:RULE)
  local w=$1 rc=$2
  shift 2
  [ "$(cat "$tmp/dx-$w.rc")" = "$rc" ] || { cat "$tmp/dx-$w.txt" >&2; fail "$w on the bus: exit $(cat "$tmp/dx-$w.rc"), expected $rc"; }
  local failing
  failing=$(/usr/bin/python3 -c "
import json, sys
f = json.load(open(sys.argv[1]))['files'][0]
bus = [k for k, v in f['violation_counts'].items() if v]
track = ['track:' + k for k, v in f['track']['violation_counts'].items() if v]
print(' '.join(sorted(bus) + sorted(track)))" "$tmp/dx-$w.json")
  [ "$failing" = "$*" ] || { cat "$tmp/dx-$w.txt" >&2; fail "$w on the bus: failing '$failing', expected '$*'"; }
}
bus_expect straight 0
bus_expect bend 1 reach
bus_expect obstacle 1 reach track:collision
bus_expect narrow 1 track:collision
grep -q "AX-12A horn model's prediction from the goal positions" "$tmp/dx-straight.txt" || fail "the bus loop's horn is not the AX-12A's"

# the path plot: the walls, the track by state, the footprint where it touched
if command -v gnuplot >/dev/null; then
  "$bin" check "$tmp/obstacle.vcd" --spec "$spec" --state-signal PORTD --world "$src/worlds/obstacle.toml" \
    --plot "$tmp/path.svg" --plot-kind path -q && fail "obstacle: the plotted check passed"
  for want in "walls" "state 9 QF→⊥" "state 11 QF→⊤" "collision: the footprint (0.12 m) touching" "not a measurement"; do
    grep -qF "$want" "$tmp/path.svg" || fail "the path plot lacks '$want'"
  done
  if "$bin" check "$tmp/obstacle.vcd" --spec "$spec" --plot "$tmp/nopath.svg" --plot-kind path -q 2>"$tmp/nopath.txt"; then
    fail "a path plot without --world was drawn"
  fi
  grep -q "path draws the robot's track among the walls: it needs --world" "$tmp/nopath.txt" || { cat "$tmp/nopath.txt" >&2; fail "no reason given for the missing path plot"; }
fi

# The firmware's decisions against servoscope's own Para-analyzer, from
# outside the firmware: the distances the VCD says the sensors saw at each
# frame, turned into the cm the firmware read (the loop's 10 mV/cm, simavr's
# ADC = mV × 1023 / 5000, the firmware's × 500 / 1024 rounded), run through
# `servoscope para`; every frame's PORTD must be the state it gives.
for w in straight obstacle bend; do
  /usr/bin/python3 - "$tmp/$w.vcd" "$bin" "$spec" "$tmp/$w-sensors.csv" >"$tmp/$w-para.txt" <<'PY' ||
import json, subprocess, sys
vcd, servoscope, spec, log = sys.argv[1:5]
ids, t = {}, 0
rises, port, dist = [], [], {i: [] for i in range(6)}
names = {}
for line in open(vcd):
    if line.startswith('$var'):
        p = line.split(); names[p[3]] = p[4]
    elif line.startswith('#'):
        t = int(line[1:])
    elif line[0] in '01' and names.get(line[1:].strip()) == 'OC1A':
        if line[0] == '1': rises.append(t)
    elif line.startswith('b'):
        v, i = line[1:].split()
        if names[i] == 'PORTD': port.append((t, int(v, 2)))
    elif line.startswith('r'):
        v, i = line[1:].split()
        n = names[i]
        if n.startswith('s') and n.endswith('_m'): dist[int(n[1]) - 1].append((t, float(v)))
TICK = 625  # 100 ps units a CPU cycle
def at(series, when):
    lo, hi, best = 0, len(series) - 1, series[0][1]
    while lo <= hi:
        mid = (lo + hi) // 2
        if series[mid][0] <= when: best, lo = series[mid][1], mid + 1
        else: hi = mid - 1
    return best
def cm(d):  # the loop's mV, simavr's ADC (x 1023 / 5000), the firmware's rounding (x 500 / 1024)
    mv = min(5000, round(d * 1000)); adc = mv * 1023 // 5000
    return min(255, (adc * 500 + 512) // 1024)
rows, want = [], []
for r in rises[1:-1]:
    # the ADC converts within 0.7 ms of the frame's start; the loop's step
    # grid (1 ms) is the same every frame: take the step in force then
    reading = [cm(at(dist[i], r + 7_000_000)) for i in range(6)]
    early = [cm(at(dist[i], r)) for i in range(6)]
    if reading != early: continue  # a step boundary inside the conversions: either could be read
    rows.append(reading)
    want.append(at(port, r + 9_000_000))  # what the firmware wrote in this frame
with open(log, 'w') as f:
    f.write('time_s,s1,s2,s3,s4,s5,s6\n')
    for k, row in enumerate(rows): f.write(f"{0.02 * (k + 1):.3f}," + ",".join(map(str, row)) + "\n")
got = [e['state'] for e in json.loads(subprocess.run([servoscope, 'para', '--sensors', log, '--spec', spec, '--json', '-'], check=True, capture_output=True, text=True).stdout)]
bad = [(k, w, g) for k, (w, g) in enumerate(zip(want, got)) if w != g]
print(f"{len(rows)} frames, {len(set(want))} states, {len(bad)} disagree{': ' + str(bad[:3]) if bad else ''}")
sys.exit(1 if bad or len(rows) < 100 else 0)
PY
    fail "$w: the firmware's states disagree with the Para-analyzer on the distances: $(cat "$tmp/$w-para.txt")"
done

# deterministic: the same world gives the same VCD, byte for byte
SERVOSCOPE_BUILD=$build "$src/scripts/corridor" "$src/worlds/straight.toml" -o "$tmp/again.vcd" 2>/dev/null
cmp "$tmp/straight.vcd" "$tmp/again.vcd" || fail "two runs of one world differ"
# the firmware really steers: the straight corridor's track follows the
# states the firmware wrote, and the pin's widths are the state table's
grep -Eq "^ +9 QF→⊥ +[0-9]+ +1\.111 ms" "$tmp/straight.txt" || fail "straight: state 9's pulses are not the table's 1.111 ms"

# The rules on a track of plain arithmetic: 1 m/s along y = 0 for 10 s, a
# wall along y = 0.5 and one across the way at x = 6 (world below). The
# footprint (0.12 m) touches it when the centre reaches x = 5.88, at
# 5.88 s, and the track goes on through it; the least clearance is -0.12 m
# (the centre on the wall), under the spec's 0.2 m; the goal (x = 9) is
# passed at 9 s, after the 8 s timeout.
cat >"$tmp/track.vcd" <<'VCD'
$timescale 1 ms $end
$scope module robot $end
$var real 64 x x_m $end
$var real 64 y y_m $end
$var wire 1 p pin $end
$upscope $end
$enddefinitions $end
VCD
/usr/bin/python3 - "$tmp/track.vcd" <<'PY'
import sys
# a pose every 10 ms, and a 1 ms pulse every 20 ms on the pin beside it
with open(sys.argv[1], 'a') as f:
    for ms in range(0, 10001, 10):
        f.write(f"#{ms}\nr{ms / 1000:.3f} x\nr0 y\n" + ("1p\n" if ms % 20 == 0 else ""))
        if ms % 20 == 0 and ms < 10000: f.write(f"#{ms + 1}\n0p\n")
PY
cat >"$tmp/track.toml" <<'TOML'
[robot]
radius_m = 0.12
[[wall]]
from = [0.0, 0.5]
to = [10.0, 0.5]
[[wall]]
from = [6.0, -1.0]
to = [6.0, 1.0]
[goal]
x_m = 9.0
timeout_s = 8
TOML
cat >"$tmp/track-spec.toml" <<'TOML'
name = "track rules"
[pulse]
min_ms = 0.5
max_ms = 2.5
[period]
nominal_ms = 20
[displacement]
min_clearance_m = 0.2
TOML
set +e
"$bin" check "$tmp/track.vcd" --spec "$tmp/track-spec.toml" --signal pin --world "$tmp/track.toml" --json "$tmp/track.json" >"$tmp/track.txt" 2>&1
rc=$?
set -e
[ "$rc" = 1 ] || { cat "$tmp/track.txt" >&2; fail "hand-made track: exit $rc, expected 1"; }
/usr/bin/python3 - "$tmp/track.json" <<'PY' || { cat "$tmp/track.txt" >&2; fail "hand-made track: wrong figures"; }
import json, sys
f = json.load(open(sys.argv[1]))
v = {r: [x for x in f['violations'] if x['rule'] == r] for r in ('collision', 'clearance', 'progress')}
c = v['collision'][0]
assert abs(c['at_s'] - 5.88) < 1e-9 and abs(c['where_m'][0] - 5.88) < 1e-9, c
assert abs(v['clearance'][0]['clearance_m'] + 0.12) < 1e-9 and v['clearance'][0]['min_clearance_m'] == 0.2, v['clearance']
p = v['progress'][0]
assert abs(p['at_s'] - 8.0) < 1e-9 and p['goal_x_m'] == 9.0 and abs(p['measured'] - 9.0) < 1e-9 and p['relation'] == '>', p
t = f['track']
assert t['poses'] == 1001 and abs(t['travelled_m'] - 10.0) < 1e-9 and abs(t['goal_at_s'] - 9.0) < 1e-9, t
# in contact from 5.88 s until the footprint leaves the wall's far side at 6.12 s (steps of 10 ms)
assert t['contacts'] == 1 and abs(t['touching_s'] - 0.24) < 0.011, t
PY

# a robot that stops: its pose is written once more, then never again, and
# the capture runs on past the timeout; the last pose holds until the end,
# so progress fails at the timeout, not "cannot tell"
printf '$timescale 1 ms $end\n$scope module robot $end\n$var real 64 x x_m $end\n$var real 64 y y_m $end\n$var wire 1 p pin $end\n$upscope $end\n$enddefinitions $end\n#0\nr0 x\nr0 y\n0p\n#1000\nr1 x\n#70000\n' >"$tmp/still.vcd"
printf '[pulse]\nmin_ms = 1\nmax_ms = 2\n' >"$tmp/still-spec.toml"
set +e
"$bin" check "$tmp/still.vcd" --spec "$tmp/still-spec.toml" --signal pin --world "$tmp/track.toml" >"$tmp/still.txt" 2>&1
set -e
grep -q "violation: progress the goal x = 9 m not passed in the timeout of 8.000 s (the robot at (1.000, 0.000) m" "$tmp/still.txt" ||
  { cat "$tmp/still.txt" >&2; fail "a robot standing still past the timeout does not fail progress"; }

# bad input: located errors, exit 2
printf '[robot]\nradius = 0.1\n' >"$tmp/bad.toml"
set +e
"$bin" check "$tmp/straight.vcd" --spec "$spec" --world "$tmp/bad.toml" >"$tmp/bad.txt" 2>&1; rc=$?
set -e
[ "$rc" = 2 ] && grep -q "bad.toml:2:[0-9]*: error: unknown key 'radius' in \[robot\]" "$tmp/bad.txt" || { cat "$tmp/bad.txt" >&2; fail "a typo in a world is not a located error"; }
set +e
"$bin" check "$src/captures/simavr/sweep.vcd" --spec "$spec" --world "$src/worlds/straight.toml" >"$tmp/nopose.txt" 2>&1; rc=$?
set -e
[ "$rc" = 2 ] && grep -q "needs the robot's track" "$tmp/nopose.txt" || { cat "$tmp/nopose.txt" >&2; fail "a capture without a pose is not refused"; }
echo "corridor loop: 4 worlds as expected with the hobby servo and with the AX-12A on its bus, the hand-made track's figures exact, deterministic"

"""The pin servoscope reconstructs from the host build's timer trace against
the pin simavr drew for the same firmware: every pulse must have the same
width within one CPU cycle (62.5 ns) plus the VCD's 10 ns grid, except in
the frames of the simulator's work-around, and nothing else.

Which frames those are, the firmware says itself: with
-DSIMAVR_TIMER1_WORKAROUND it stops and restarts the Timer1 clock (TCCR1B's
clock-select bits to 0, then back) after each write that changes the width,
and the VCD traces TCCR1B. Each restart makes simavr apply the new width in
the frame of the write, stretched, one frame before the chip: exactly the
pulse whose frame holds the restart has no twin.

usage: compare_trace_pin.py TRACE_PULSES.json PIN_PULSES.json CORRIDOR.vcd"""
import json
import sys

trace, pin = (json.load(open(p))["pulses"] for p in sys.argv[1:3])


def clock_restarts(vcd_path):
    """Times (s) where TCCR1B's clock-select bits go from 0 back to non-zero."""
    scale = {"s": 1, "ms": 1e-3, "us": 1e-6, "ns": 1e-9, "ps": 1e-12}
    ts, ident, t, last, out = None, None, 0, None, []
    with open(vcd_path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "$timescale":
                spec = "".join(w[1:-1])
                digits = spec.rstrip("afmnpsu")
                ts = int(digits) * scale[spec[len(digits):]]
            elif w[0] == "$var" and w[4] == "TCCR1B":
                ident = w[3]
            elif w[0].startswith("#"):
                t = int(w[0][1:]) * ts
            elif ident and len(w) == 2 and w[0].startswith("b") and w[1] == ident and "x" not in w[0]:
                v = int(w[0][1:], 2)
                if last is not None and not last & 7 and v & 7:
                    out.append(t)
                last = v
    return out


restarts = clock_restarts(sys.argv[3])
# the simavr pulses whose frame (this rise to the next) holds a restart
marked = {j for r in restarts for j in range(len(pin) - 1) if pin[j]["rise_s"] <= r < pin[j + 1]["rise_s"]}
assert len(marked) == len(restarts), f"{len(restarts)} clock restarts but {len(marked)} frames hold one"

tol = 62.5e-9 + 10e-9
agree, artefacts, j = 0, set(), 0
for p in trace:
    while j + 1 < len(pin) and abs(pin[j + 1]["rise_s"] - p["rise_s"]) < abs(pin[j]["rise_s"] - p["rise_s"]):
        j += 1
    q = pin[j]
    if abs(q["width_s"] - p["width_s"]) <= tol:
        agree += 1
    elif j in marked:
        artefacts.add(j)
    else:
        sys.exit(f"pulse at {p['rise_s']:.6f} s: trace {p['width_s']*1e3:.5f} ms, simavr {q['width_s']*1e3:.5f} ms "
                 "in a frame where the firmware did not restart the clock")
print(f"timer trace vs simavr pin: {agree} pulses agree within one cycle; "
      f"{len(artefacts)} differ, each in one of the {len(restarts)} frames the firmware marked by restarting the clock")
assert artefacts == marked, f"marked frames without a differing pulse: {sorted(marked - artefacts)}"

"""The pin servoscope reconstructs from the host build's timer trace against
the pin simavr drew for the same firmware: every pulse must have the same
width within one CPU cycle (62.5 ns) plus the VCD's 10 ns grid, except the
documented simulator artefact: with the work-around simavr applies a new
width in the frame of the write (and stretches it), one frame before the
chip, so the first pulse of each new width in simavr has no twin."""
import json
import sys

trace, pin = (json.load(open(p))["pulses"] for p in sys.argv[1:3])
tol = 62.5e-9 + 10e-9
agree = artefacts = 0
j = 0
for p in trace:
    while j + 1 < len(pin) and abs(pin[j + 1]["rise_s"] - p["rise_s"]) < abs(pin[j]["rise_s"] - p["rise_s"]):
        j += 1
    q = pin[j]
    if abs(q["width_s"] - p["width_s"]) <= tol:
        agree += 1
    elif j > 0 and abs(q["width_s"] - pin[j - 1]["width_s"]) > tol:
        artefacts += 1  # simavr's early (work-around) width change
    else:
        sys.exit(f"pulse at {p['rise_s']:.6f} s: trace {p['width_s']*1e3:.5f} ms, simavr {q['width_s']*1e3:.5f} ms")
print(f"timer trace vs simavr pin: {agree} pulses agree within one cycle, {artefacts} simulator artefacts")
assert agree >= len(trace) - 15, "too few pulses agree"

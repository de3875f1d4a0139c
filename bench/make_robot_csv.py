#!/usr/bin/env python3
"""Writes a benchmark logic-analyser capture of a robot: a change-only Saleae
Logic 2 CSV of 8 channels — Channel 0 a 1 kHz drive PWM, Channels 1, 2, 4 and
6 servos (1.0–2.0 ms every 20 ms, each sweeping at its own pace), Channel 3
a sonar trigger (10 µs every 60 ms), 5 and 7 idle. Deterministic.
  make_robot_csv.py OUT.csv MEGABYTES"""
import sys

out, mb = sys.argv[1], int(sys.argv[2])
target = mb << 20
servos = {1: 0.7, 2: 1.1, 4: 1.9, 6: 2.3}  # sweep rates, frames per step
level = [0] * 8
with open(out, "w", buffering=1 << 20) as f:
    f.write("Time [s],Channel 0,Channel 1,Channel 2,Channel 3,Channel 4,Channel 5,Channel 6,Channel 7\n")
    f.write("0.000000000,0,0,0,0,0,0,0,0\n")
    written, frame = 0, 0
    while written < target:
        t0 = frame * 20000  # µs
        events = []
        for k in range(20):  # the drive PWM: 300 µs high every 1 ms
            events.append((t0 + k * 1000 + 100, 0, 1))
            events.append((t0 + k * 1000 + 400, 0, 0))
        if frame % 3 == 0:
            events.append((t0 + 500, 3, 1))
            events.append((t0 + 510, 3, 0))
        for ch, rate in servos.items():
            width = 1000 + int(1000 * abs(((frame * rate / 100) % 2) - 1))
            rise = t0 + 2000 + 50 * ch
            events.append((rise, ch, 1))
            events.append((rise + width, ch, 0))
        events.sort()
        rows = []
        for us, ch, l in events:
            level[ch] = l
            rows.append("%d.%06d000,%s\n" % (us // 1000000, us % 1000000, ",".join(map(str, level))))
        text = "".join(rows)
        f.write(text)
        written += len(text)
        frame += 1

"""The pandas way to measure pulses in a scope CSV, for scripts/bench:
read_csv, then numpy for the 50 % crossings (interpolated) and the widths."""
import sys

import numpy as np
import pandas as pd

df = pd.read_csv(sys.argv[1])
t = df.iloc[:, 0].to_numpy()
v = df.iloc[:, 1].to_numpy()
mid = (v.min() + v.max()) / 2
above = v > mid
k = np.flatnonzero(above[1:] != above[:-1])  # crossing between k and k+1
tc = t[k] + (mid - v[k]) / (v[k + 1] - v[k]) * (t[k + 1] - t[k])
rising = above[k + 1]
rises, falls = tc[rising], tc[~rising]
if falls.size and rises.size and falls[0] < rises[0]:
    falls = falls[1:]
n = min(rises.size, falls.size)
w = falls[:n] - rises[:n]
print(f"{n} pulses, width min {w.min():.9f} max {w.max():.9f}")

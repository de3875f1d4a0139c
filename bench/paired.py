#!/usr/bin/env python3
"""Times commands in interleaved rounds: A, B, [C…], A, B, … (one warm-up
round first). Prints JSON: each command's median seconds, and the median
over the rounds of A's time over each command's in the same round.

Why not hyperfine: it runs one command's rounds, then the next's. On the
2-core virtual machine this project is measured on, the speed of a core
changes by a third for seconds at a time (a neighbour on the host), so a
ratio of two hyperfine medians measured a minute apart swung between 1.4
and 1.8 for the same two binaries. A ratio within a round compares the
two under the same conditions; its median over the rounds is what is quoted.

  paired.py ROUNDS 'cmd A' 'cmd B' ['cmd C' …]
"""
import json
import shlex
import statistics
import subprocess
import sys
import time


def run(cmd):
    t0 = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - t0


def main():
    rounds = int(sys.argv[1])
    cmds = [shlex.split(c) for c in sys.argv[2:]]
    for c in cmds:
        run(c)  # warm-up: the file in the page cache, the binary mapped
    times = [[] for _ in cmds]
    for _ in range(rounds):
        for k, c in enumerate(cmds):
            times[k].append(run(c))
    out = []
    for k, c in enumerate(cmds):
        ratios = [a / b for a, b in zip(times[0], times[k])]
        out.append({"command": " ".join(c), "median": statistics.median(times[k]), "min": min(times[k]),
                    "ratio_to_first": statistics.median(ratios)})
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()

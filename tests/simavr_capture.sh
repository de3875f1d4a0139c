#!/usr/bin/env bash
# Firmware in the loop: rebuild the firmware, rerun simavr, and require the
# committed capture to be exactly what the sources produce, and to pass its
# spec. Exit 77 (skipped) when the AVR tools are not installed.
set -euo pipefail
root=$1 bin=$2
command -v avr-gcc >/dev/null && command -v simavr >/dev/null || { echo "avr-gcc/simavr not installed: skipped"; exit 77; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$root/scripts/capture-simavr" "$out"
for f in "$out"/*.vcd; do
  name=$(basename "$f")
  cmp "$f" "$root/captures/simavr/$name" || {
    echo "captures/simavr/$name differs from what its firmware produces now: run scripts/capture-simavr" >&2; exit 1; }
done
"$bin" check "$out/sweep.vcd" --spec "$root/specs/hobby-servo-180.toml" --junit "$out/sweep.xml"
grep -q 'failures="0"' "$out/sweep.xml"

#!/usr/bin/env bash
# find_package(servoscope) from an installed prefix: a small rig program
# (consumer/) links servoscope::core and reads the firmware's capture. Its
# figures are the firmware's schedule (captures/README.md: 170 pulses of
# 1.0–2.0 ms) and agree with the command line's.
#   cmake_package.sh SRC BUILD CXX "CXXFLAGS"
. "$(dirname "$0")/lib.sh"
cxx=$1 flags=${2:-}
p=$tmp/prefix
install_into "$p"
cmake -S "$src/tests/install/consumer" -B "$tmp/rig" -DCMAKE_PREFIX_PATH="$p" -DCMAKE_CXX_COMPILER="$cxx" \
      -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_BUILD_TYPE=Release >"$tmp/cmake.log" 2>&1 ||
  { cat "$tmp/cmake.log" >&2; fail "find_package(servoscope) did not configure"; }
cmake --build "$tmp/rig" >"$tmp/build.log" 2>&1 || { cat "$tmp/build.log" >&2; fail "the rig did not build"; }
out=$("$tmp/rig/rig" "$src/captures/simavr/sweep.vcd" OC1A "$p/share/servoscope/specs/hobby-servo-180.toml") ||
  fail "the rig's check did not pass: $out"
echo "rig: $out"
read -r _ n _ min _ max _ verdict <<<"$out"
[ "$n" = 170 ] || fail "the rig counted $n pulses, the firmware made 170"
awk -v a="$min" -v b="$max" 'BEGIN { exit !(a > 0.00099 && a < 0.00101 && b > 0.00199 && b < 0.00201) }' ||
  fail "the rig's widths $min–$max s are not the firmware's 1.0–2.0 ms"
cli=$("$p/bin/servoscope" measure "$src/captures/simavr/sweep.vcd" --signal OC1A --json -)
/usr/bin/python3 - "$cli" "$min" "$max" <<'PY' || fail "the rig and the command line disagree"
import json, sys
w = json.loads(sys.argv[1])["width_s"]
assert abs(w["min"] - float(sys.argv[2])) < 1e-9 and abs(w["max"] - float(sys.argv[3])) < 1e-9, w
PY
echo "find_package(servoscope): servoscope::core linked, the rig's figures are the firmware's"

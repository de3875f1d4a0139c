#!/usr/bin/env bash
# cpack's Debian package of the tool: its Depends name the package of every
# shared library the binary needs (objdump's NEEDED, dpkg -S: computed here
# independently of dpkg-shlibdeps), it Recommends gnuplot-nox, and the binary
# unpacked from it checks a bundled capture against the spec it ships.
. "$(dirname "$0")/lib.sh"
command -v dpkg-deb >/dev/null && command -v dpkg-shlibdeps >/dev/null || { echo "dpkg-dev is not installed"; exit 77; }
cpack --config "$build/CPackConfig.cmake" -B "$tmp/pkg" >"$tmp/cpack.log" 2>&1 || { cat "$tmp/cpack.log" >&2; fail "cpack"; }
debs=("$tmp"/pkg/servoscope_*.deb)
deb=${debs[0]}
[ -e "$deb" ] || fail "cpack wrote no servoscope_*.deb: $(ls "$tmp/pkg")"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
# the package names alone, a line each: "libc6 (>= 2.35), libzip4 (>= 1.0)" → libc6, libzip4
named=$(tr ',' '\n' <<<"$depends" | sed 's/(.*//; s/[[:space:]]//g')
[ "$(dpkg-deb -f "$deb" Recommends)" = gnuplot-nox ] || fail "Recommends: $(dpkg-deb -f "$deb" Recommends)"
dpkg-deb -x "$deb" "$tmp/root"
bin=$tmp/root/usr/bin/servoscope
[ -x "$bin" ] || fail "the package holds no /usr/bin/servoscope"
for lib in $(objdump -p "$bin" | awk '$1 == "NEEDED" { print $2 }'); do
  # (awk reads to the end: exiting early would kill ldconfig with SIGPIPE,
  # which pipefail turns into a silent failure of the whole test)
  path=$(ldconfig -p | awk -v l="$lib" '$1 == l && /x86-64/ && !found { print $NF; found = 1 }')
  [ -n "$path" ] || fail "$lib is not on this machine"
  # dpkg knows a library by the path its package installed (merged /usr:
  # /lib or /usr/lib), so both the link and its target are asked
  pkg=
  for q in "$path" "$(readlink -f "$path")" "${path#/usr}" "/usr$path"; do
    pkg=$(dpkg -S "$q" 2>/dev/null | head -1 | cut -d: -f1) || true
    [ -n "$pkg" ] && break
  done
  [ -n "$pkg" ] || fail "no package of this machine holds $path"
  grep -qxF "$pkg" <<<"$named" || fail "the binary needs $lib ($pkg), which Depends does not name"
done
# libzip is loaded when a sigrok session is read, not linked: Depends names
# its package too, and the packaged binary reads a session through it
zipso=$(strings "$bin" | awk '/^libzip\.so\.[0-9]+$/ && !found { print; found = 1 }')  # (awk reads to the end, as above)
[ -n "$zipso" ] || fail "the binary names no libzip SONAME to load"
zippath=$(ldconfig -p | awk -v l="$zipso" '$1 == l && /x86-64/ && !found { print $NF; found = 1 }')
zippkg=$(dpkg -S "$(readlink -f "$zippath")" 2>/dev/null | head -1 | cut -d: -f1) || true
[ -n "$zippkg" ] || zippkg=$(dpkg -S "$zippath" 2>/dev/null | head -1 | cut -d: -f1) || true
[ -n "$zippkg" ] || fail "no package of this machine holds $zipso"
grep -qxF "$zippkg" <<<"$named" || fail "the binary loads $zipso ($zippkg), which Depends does not name"
python3 - "$tmp/one.sr" <<'PY'
import sys, zipfile
# a session as libsigrok's srzip writes it: one logic probe at 1 MHz, a 1.5 ms pulse every 20 ms
with zipfile.ZipFile(sys.argv[1], "w") as z:
    z.writestr("version", "2")
    z.writestr("metadata", "[global]\nsigrok version=0.5.2\n\n[device 1]\ncapturefile=logic-1\n"
                           "total probes=1\nsamplerate=1 MHz\nunitsize=1\nprobe1=PWM\n")
    z.writestr("logic-1-1", bytes((1 if i % 20000 < 1500 else 0) for i in range(200000)))
PY
"$bin" measure "$tmp/one.sr" --json - >"$tmp/one.json" || fail "the packaged binary could not read a sigrok session"
# the script's own schedule: ten frames, the first high from the capture's
# start (no rising edge seen), so nine pulses of 1.5 ms, 20 ms apart
python3 - "$tmp/one.json" <<'PY' || fail "the session's pulses are not the ones written: $(head -c 300 "$tmp/one.json")"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["format"] == "sigrok-session" and r["count"] == 9, (r["format"], r["count"])
assert abs(r["width_s"]["mean"] - 0.0015) < 1e-9 and abs(r["period_s"]["mean"] - 0.02) < 1e-9, r
PY
for f in usr/share/man/man1/servoscope.1 usr/share/bash-completion/completions/servoscope \
         usr/share/servoscope/specs/hobby-servo-180.toml; do
  [ -e "$tmp/root/$f" ] || fail "the package holds no /$f"
done
[ ! -e "$tmp/root/usr/include" ] || fail "the tool's package holds the headers"
"$bin" check "$src/captures/simavr/sweep.vcd" --signal OC1A --spec "$tmp/root/usr/share/servoscope/specs/hobby-servo-180.toml" \
  --quiet || fail "the packaged binary's check of sweep.vcd did not pass"
echo "$(basename "$deb"): Depends computed (and $zippkg for the loaded $zipso), Recommends gnuplot-nox, the packaged binary passes sweep.vcd and reads a session"

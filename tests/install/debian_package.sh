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
for f in usr/share/man/man1/servoscope.1 usr/share/bash-completion/completions/servoscope \
         usr/share/servoscope/specs/hobby-servo-180.toml; do
  [ -e "$tmp/root/$f" ] || fail "the package holds no /$f"
done
[ ! -e "$tmp/root/usr/include" ] || fail "the tool's package holds the headers"
"$bin" check "$src/captures/simavr/sweep.vcd" --signal OC1A --spec "$tmp/root/usr/share/servoscope/specs/hobby-servo-180.toml" \
  --quiet || fail "the packaged binary's check of sweep.vcd did not pass"
echo "$(basename "$deb"): Depends computed, Recommends gnuplot-nox, the packaged binary passes sweep.vcd"

#!/usr/bin/env bash
# `cmake --install build --prefix P` gives a tool that works from P: the
# binary checks a bundled capture against the installed spec, man renders
# servoscope(1) without a warning, and bash completes from the installed script.
. "$(dirname "$0")/lib.sh"
p=$tmp/prefix
install_into "$p"
for f in bin/servoscope share/man/man1/servoscope.1 share/bash-completion/completions/servoscope \
         share/servoscope/specs/hobby-servo-180.toml share/servoscope/specs/corridor-robot.toml \
         share/servoscope/specs/README.md include/servoscope/check/analysis.hpp \
         lib/cmake/servoscope/servoscopeConfig.cmake lib/libservoscope_read.a; do
  [ -e "$p/$f" ] || fail "cmake --install did not write $f"
done

# the installed binary on the firmware's capture: 170 pulses, it passes
out=$("$p/bin/servoscope" check "$src/captures/simavr/sweep.vcd" --signal OC1A \
        --spec "$p/share/servoscope/specs/hobby-servo-180.toml" --json -) || fail "the installed binary's check failed"
/usr/bin/python3 - "$out" <<'PY' || fail "the installed binary's figures"
import json, sys
r = json.loads(sys.argv[1])
r = r[0] if isinstance(r, list) else r
assert r["verdict"] == "pass", r["verdict"]
assert r["width_s"]["count"] == 170, r["width_s"]["count"]
PY

# servoscope(1): groff finds nothing to warn of, and man shows every section
if command -v groff >/dev/null; then
  warn=$(groff -k -man -Tutf8 -ww -z "$p/share/man/man1/servoscope.1" 2>&1) || fail "groff: $warn"
  [ -z "$warn" ] || fail "groff warns: $warn"
  page=$(MANWIDTH=120 man -l "$p/share/man/man1/servoscope.1" 2>/dev/null | col -b)
  for s in NAME SYNOPSIS DESCRIPTION COMMANDS "EXIT STATUS" FILES EXAMPLES; do
    grep -q "^$s" <<<"$page" || fail "servoscope(1) has no $s section"
  done
  grep -q -- "--bench" <<<"$page" || fail "servoscope(1) does not render check's --bench"
fi

# bash completion from the installed script
complete_words() {  # the words bash offers for a command line ending in $*
  bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _servoscope; printf "%s\n" "${COMPREPLY[@]}"' \
    _ "$p/share/bash-completion/completions/servoscope" "$@"
}
[ "$(complete_words servoscope che)" = check ] || fail "servoscope che<TAB>: $(complete_words servoscope che)"
[ "$(complete_words servoscope check --spe)" = --spec ] || fail "check --spe<TAB>: $(complete_words servoscope check --spe)"
grep -qx -- --bench <<<"$(complete_words servoscope check --)" || fail "check --<TAB> does not offer --bench"
# after an option that takes a path, a path
mkdir "$tmp/specs" && touch "$tmp/specs/pan.toml"
[ "$(cd "$tmp" && complete_words servoscope check x.vcd --spec specs/p)" = specs/pan.toml ] ||
  fail "check --spec specs/p<TAB>: $(cd "$tmp" && complete_words servoscope check x.vcd --spec specs/p)"
echo "installed tree: binary, man page, completion, specs, headers and CMake package in place"

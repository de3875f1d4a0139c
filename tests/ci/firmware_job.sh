#!/usr/bin/env bash
# The CI job of ci/ as GitHub would run it: servoscope installed into a
# prefix, ci/firmware-check with GITHUB_ACTIONS=true and a step summary file.
# The firmware's captures must pass, with the installed specs, the JUnit
# reports and the summary written and the PASS notices annotated; and both
# workflow files must run that script after installing servoscope.
#   firmware_job.sh SRC BUILD
. "$(dirname "$0")/../lib.sh"
need avr-gcc simavr
build=$bin

cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
out=$(GITHUB_ACTIONS=true GITHUB_STEP_SUMMARY="$tmp/summary.md" SERVOSCOPE="$tmp/prefix/bin/servoscope" \
      "$src/ci/firmware-check" "$tmp/reports" 2>&1) || { echo "$out" >&2; fail "ci/firmware-check did not pass"; }
[ "$(grep -c '^::notice title=servoscope%3A PASS::1 of 1 signal passed' <<<"$out")" = 2 ] ||
  { echo "$out" >&2; fail "two PASS notices were expected"; }
! grep -q '^::error' <<<"$out" || fail "error annotations on passing firmware: $(grep '^::error' <<<"$out")"
[ "$(grep -c '^### servoscope: PASS' "$tmp/summary.md")" = 2 ] || fail "the summary lacks its two verdicts"
for x in sweep corridor; do
  grep -q '<testsuites name="servoscope"' "$tmp/reports/$x.xml" || fail "no JUnit report $x.xml"
  grep -q "\"spec\": \"$tmp/prefix/share/servoscope/specs/" "$tmp/reports/$x.json" || fail "$x was not checked against the installed spec"
done

# the workflows: install servoscope, then run exactly this script, keep the JUnit
/usr/bin/python3 - "$src/ci" <<'PY' || fail "the workflow files"
import sys, yaml
ci = sys.argv[1]
gh = yaml.safe_load(open(f"{ci}/github-actions.yml"))
runs = [s.get("run", "") for job in gh["jobs"].values() for s in job["steps"]]
install = next(i for i, r in enumerate(runs) if "cmake --install" in r)
check = next(i for i, r in enumerate(runs) if r.strip().startswith("ci/firmware-check"))
assert install < check, "GitHub: the check runs before servoscope is installed"
gl = yaml.safe_load(open(f"{ci}/gitlab-ci.yml"))["servo-timing"]
script = gl["script"]
assert any("cmake --install" in s for s in script) and script[-1].startswith("ci/firmware-check build/ci"), script
assert gl["artifacts"]["reports"]["junit"] == "build/ci/*.xml"
PY
echo "ci/firmware-check: both captures pass with the installed servoscope; JUnit, summary and annotations written"

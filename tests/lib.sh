# What the shell tests ctest runs share, sourced first:
#   . "$(dirname "$0")/../lib.sh"
# strict mode; $src and $bin, the script's first two arguments (the source
# tree, and the binary or build tree); $tmp, a scratch folder removed on every
# exit; fail, which says what failed; need, which skips the test (exit 77)
# when a tool is missing.
set -euo pipefail
src=$1 bin=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/servoscope-$(basename "$0" .sh)-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
need() {
  local t
  for t in "$@"; do command -v "$t" >/dev/null || { echo "$t is not installed: skipped"; exit 77; }; done
}

# Shared by the install tests: the source and build trees from ctest, a
# scratch folder removed on every exit, and a failure that says what failed.
set -euo pipefail
src=$1 build=$2
shift 2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/servoscope-install-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# the tree `cmake --install` writes under a prefix
install_into() { cmake --install "$build" --prefix "$1" >/dev/null; }

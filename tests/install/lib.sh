# Shared by the install tests: the source and build trees from ctest, a
# scratch folder removed on every exit, and a failure that says what failed.
. "$(dirname "$0")/../lib.sh"
build=$bin
shift 2
# the tree `cmake --install` writes under a prefix
install_into() { cmake --install "$build" --prefix "$1" >/dev/null; }

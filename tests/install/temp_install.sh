# temp_install.sh, sourced by the tests that build against an installed
# mavuq (sh has no arguments for a sourced file: it defines a function).
#
# install_mavuq BUILD CMAKE FILE...: mavuq installed from BUILD by CMAKE
# into $prefix, in the fresh temporary directory $tmp, removed when the
# test exits; the test fails when the install does or a FILE (relative to
# the prefix) was not installed.
install_mavuq() {
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/mavuq-install.XXXXXX")
    trap 'rm -rf "$tmp"' EXIT
    trap 'exit 1' HUP INT TERM
    prefix=$tmp/prefix
    echo "== install into $prefix"
    "$2" --install "$1" --prefix "$prefix" > "$tmp/install.log" 2>&1 || {
        cat "$tmp/install.log" >&2
        echo "cmake --install failed" >&2
        exit 1
    }
    shift 2
    for f in "$@"; do
        [ -e "$prefix/$f" ] || { echo "not installed: $prefix/$f" >&2; exit 1; }
    done
}

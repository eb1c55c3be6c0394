# temp_install.sh, sourced by the tests that build against an installed
# mavuq (sh has no arguments for a sourced file: it defines functions).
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

# standalone_plugin SO...: each plugin needs nothing of libmavuq (no mq_
# symbol undefined, no libmavuq needed), or the test fails.
standalone_plugin() {
    for so in "$@"; do
        [ -f "$so" ] || { echo "no $so was made" >&2; exit 1; }
        if nm -D --undefined-only "$so" | grep -q ' mq_'; then
            nm -D --undefined-only "$so" >&2
            echo "$so calls into libmavuq" >&2
            exit 1
        fi
        if readelf -d "$so" | grep NEEDED | grep -q mavuq; then
            echo "$so links libmavuq" >&2
            exit 1
        fi
    done
}

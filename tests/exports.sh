#!/bin/sh
# exports.sh LIBMAVUQ INCLUDE_DIR [LUA_MODULE]
#
# libmavuq exports exactly what its public headers declare with MQ_API:
# every defined dynamic symbol is one of those names, and every one of
# those names is exported. The Lua module exports luaopen_mavuq alone.
set -eu
lib=$1
include=$2
module=${3:-}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mavuq-exports.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# the names declared after MQ_API (a declaration may wrap: join the lines)
cat "$include"/*.h | tr '\n' ' ' | tr ';' '\n' | grep 'MQ_API' |
    sed -n 's/.*MQ_API[^(]*[^A-Za-z0-9_]\(mq_[A-Za-z0-9_]*\) *(.*/\1/p' | sort -u > "$tmp/declared"
nm -D --defined-only "$lib" | awk '{ print $3 }' | grep -v '^_' | sort -u > "$tmp/exported"
status=0
if [ ! -s "$tmp/declared" ]; then
    echo "no MQ_API declaration found in $include" >&2
    exit 1
fi
extra=$(comm -13 "$tmp/declared" "$tmp/exported")
missing=$(comm -23 "$tmp/declared" "$tmp/exported")
if [ -n "$extra" ]; then
    echo "exported but not declared in the public headers:" >&2
    echo "$extra" >&2
    status=1
fi
if [ -n "$missing" ]; then
    echo "declared with MQ_API but not exported:" >&2
    echo "$missing" >&2
    status=1
fi
echo "libmavuq: $(wc -l < "$tmp/exported") symbols exported, all declared in the public headers"
if [ -n "$module" ]; then
    others=$(nm -D --defined-only "$module" | awk '{ print $3 }' | grep -v '^_' |
             grep -v '^luaopen_mavuq$' || true)
    if [ -n "$others" ]; then
        echo "the Lua module exports more than luaopen_mavuq:" >&2
        echo "$others" >&2
        status=1
    else
        echo "the Lua module: luaopen_mavuq alone"
    fi
fi
exit $status

#!/bin/sh
# fuzz.sh - the API fuzzer (tests/lua/fuzz.lua) for longer: many seeds of
# many calls, under AddressSanitizer and UBSan, each seed in an empty
# directory of its own. A seed that fails keeps its directory, with the
# log of its calls (the last line is the call that crashed).
#
#   sh scripts/fuzz.sh [seeds [calls [first_seed]]]    (defaults: 20, 50000, 1)
#
# It uses the sanitize build in build-sanitize/ (as scripts/test.sh makes
# it), building it when it has no mavuq yet; BUILD=dir names another.
set -eu
cd "$(dirname "$0")/.."
seeds=${1:-20}
calls=${2:-50000}
first=${3:-1}
build=${BUILD:-build-sanitize}
if [ ! -x "$build/mavuq" ]; then
    cmake -S . -B "$build" -DMAVUQ_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
    cmake --build "$build" -j"$(nproc)"
fi
prog=$(cd "$build" && pwd)/mavuq
script=$(pwd)/tests/lua/fuzz.lua
out=$(mktemp -d "${TMPDIR:-/tmp}/mavuq-fuzz.XXXXXX")
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=0
seed=$first
while [ "$seed" -lt $((first + seeds)) ]; do
    dir=$out/seed$seed
    mkdir "$dir"
    if (cd "$dir" && MAVUQ_FUZZ_LOG=$dir/calls.log "$prog" "$script" "$seed" "$calls" \
            >/dev/null 2>"$dir/stderr"); then
        grep '^fuzz: seed' "$dir/stderr"
        rm -r "$dir"
    else
        echo "seed $seed FAILED: see $dir (stderr, calls.log); its last call:"
        tail -n 1 "$dir/calls.log"
        failed=$((failed + 1))
    fi
    seed=$((seed + 1))
done
echo "$seeds seeds of $calls calls: $failed failed"
[ "$failed" -eq 0 ] && rmdir "$out"
[ "$failed" -eq 0 ]

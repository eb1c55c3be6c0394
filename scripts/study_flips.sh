#!/bin/sh
# study_flips.sh - the bit flips of tests/lua/study_damage.lua for longer:
# every kind of study file in a process of its own, for several seeds, so
# that a crash is one run's and the others still run. A run that fails
# keeps its log, whose last line is the damage that was being loaded.
#
#   sh scripts/study_flips.sh [flips [seeds [first_seed]]]   (defaults: 4000, 1, 1)
#
# flips is per kind of samples, a quarter of it per surrogate: the
# defaults make 16 000 flips of the four kinds of samples and 4 000 of the
# four surrogates, 5 to 10 minutes in a release build. It uses the build
# in build/ (BUILD=dir names another, e.g. a sanitize build, whose leak
# check then leaves HDF5's own allocations out as ctest does).
set -eu
cd "$(dirname "$0")/.."
flips=${1:-4000}
seeds=${2:-1}
first=${3:-1}
build=${BUILD:-build}
prog=$(cd "$build" && pwd)/mavuq
[ -x "$prog" ] || { echo "study_flips.sh: no $prog: build it first" >&2; exit 2; }
export LUA_PATH="$(pwd)/tests/lua/?.lua"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export LSAN_OPTIONS=suppressions=$(pwd)/tests/lsan_hdf5.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
out=$(mktemp -d "${TMPDIR:-/tmp}/mavuq-flips.XXXXXX")
failed=0
runs=0
seed=$first
while [ "$seed" -lt $((first + seeds)) ]; do
    for kind in montecarlo failed moments correlated regression lars omp projection; do
        log=$out/$kind.$seed.log
        runs=$((runs + 1))
        if MAVUQ_FLIPS=$flips MAVUQ_FLIP_SEED=$seed MAVUQ_FLIP_KINDS=$kind MAVUQ_FLIP_TRACE=1 \
                "$prog" tests/lua/study_damage.lua >"$log.out" 2>"$log"; then
            grep '^  ' "$log.out" | sed "s/\$/ (seed $seed)/"
            rm "$log" "$log.out"
        else
            echo "$kind, seed $seed FAILED (status $?): see $log; the damage it was loading:"
            grep -v '^scenario:' "$log" | grep ': \(bit\|cut\)' | tail -n 1
            failed=$((failed + 1))
        fi
    done
    seed=$((seed + 1))
done
echo "$runs runs of $flips flips per kind of samples: $failed failed"
[ "$failed" -eq 0 ] && rm -rf "$out"
[ "$failed" -eq 0 ]

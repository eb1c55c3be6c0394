#!/bin/sh
# compare.sh BASE_BUILD NEW_BUILD [ROUNDS]
#
# The benchmarks of two builds in one run, so that they see the same
# machine: each benchmark of BASE_BUILD and of NEW_BUILD runs ROUNDS times
# (default 5), the two alternating, and every figure it prints is shown as
# the median over the rounds for each build and their ratio new / base.
# Build the benchmarks of both first (cmake --build DIR --target
# bench_plant bench_closed_loop bench_pce bench_ensemble mavuq_shell);
# nominal_runs.lua (beside this script) runs in each build's shell.
#
# The cores of a shared machine need not run alike, so bench_plant,
# bench_closed_loop and bench_pce run on one CPU for both builds
# (COMPARE_CPU, by default the last one; the BLAS then has one thread);
# bench_ensemble, which measures threads, runs where the system puts it.
set -eu
base=$1
new=$2
rounds=${3:-5}
cpu=${COMPARE_CPU:-$(($(nproc) - 1))}
here=$(dirname "$0")
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mavuq-compare.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# The benchmark b of the build in directory $1.
bench() {
    case $b in
    bench_plant | bench_closed_loop | bench_pce) taskset -c "$cpu" "$1/bench/$b" ;;
    nominal_runs) "$1/mavuq" "$here/nominal_runs.lua" ;;
    *) "$1/bench/$b" ;;
    esac
}

for b in bench_plant bench_closed_loop bench_pce bench_ensemble nominal_runs; do
    : > "$tmp/base"
    : > "$tmp/new"
    r=0
    while [ "$r" -lt "$rounds" ]; do
        bench "$base" >> "$tmp/base"
        bench "$new" >> "$tmp/new"
        r=$((r + 1))
    done
    echo "$b (median of $rounds runs each)"
    # a figure: an indented line "  label  [median]  number unit ..."
    for side in base new; do
        awk -v side="$side" '
            /^  / && !/checksum/ {
                n = split($0, f, /  +/)
                label = f[2]
                for (i = 3; i <= n; i++)
                    if (f[i] ~ /^[0-9.]+/) {
                        split(f[i], v, " ")
                        print side "\t" label "\t" v[1]
                        break
                    }
            }' "$tmp/$side"
    done | awk -F '\t' '
        { key = $2; if (!(key in seen)) { seen[key] = 1; order[++nk] = key }
          vals[$1, key] = vals[$1, key] " " $3 }
        function median(s,   a, n, i, j, t) {
            n = split(s, a, " ")
            for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++)
                if (a[j] + 0 < a[i] + 0) { t = a[i]; a[i] = a[j]; a[j] = t }
            return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
        }
        END {
            printf "  %-40s %12s %12s %8s\n", "figure", "base", "new", "new/base"
            for (k = 1; k <= nk; k++) {
                key = order[k]; b = median(vals["base", key]); n = median(vals["new", key])
                printf "  %-40s %12.4g %12.4g %8.3f\n", key, b, n, (b > 0 ? n / b : 0)
            }
        }'
done

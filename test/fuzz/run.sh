#!/bin/sh
# The libFuzzer harnesses (test/fuzz/README.md).
# Usage: run.sh check BINDIR TARGET...   replay corpus/<t> and regress/<t>, then a
#                                        deterministic short run (-seed=1, FUZZ_RUNS inputs)
#        run.sh fuzz BINDIR WORKDIR TARGET...  fuzz each for FUZZ_SECONDS; new inputs go to
#                                        WORKDIR/corpus/<t>, crashes to test/fuzz/regress/<t>/
set -eu
here=$(cd "$(dirname "$0")" && pwd)
mode=$1 bin=$2
shift 2
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
opts="-timeout=10 -rss_limit_mb=2048 -max_len=65536"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
export TMPDIR=$tmp
case $mode in
check)
    for t; do
        mkdir -p "$tmp/new-$t"
        dirs="$here/corpus/$t"
        [ -d "$here/regress/$t" ] && dirs="$dirs $here/regress/$t"
        # -runs=0: every input of the directories once
        "$bin/fuzz_$t" $opts -runs=0 $dirs >"$tmp/$t.log" 2>&1 ||
            { cat "$tmp/$t.log"; echo "fuzz $t: a corpus or regression input fails"; exit 1; }
        # new inputs go to the scratch directory (the first), never into the tree
        "$bin/fuzz_$t" $opts -seed=1 -runs="${FUZZ_RUNS:-3000}" "$tmp/new-$t" $dirs \
            >"$tmp/$t.log" 2>&1 ||
            { cat "$tmp/$t.log"; echo "fuzz $t: the deterministic run (-seed=1) fails"; exit 1; }
        echo "fuzz $t: $(find $dirs -type f | wc -l) inputs replayed, $(grep -o 'Done [0-9]* runs' \
            "$tmp/$t.log" | tail -1)"
    done ;;
fuzz)
    work=$1
    shift
    found=""
    for t; do
        mkdir -p "$work/corpus/$t" "$here/regress/$t"
        echo "fuzz $t: ${FUZZ_SECONDS:-60} s"
        "$bin/fuzz_$t" $opts -max_total_time="${FUZZ_SECONDS:-60}" -print_final_stats=1 \
            -artifact_prefix="$here/regress/$t/" "$work/corpus/$t" "$here/corpus/$t" \
            >"$work/$t.log" 2>&1 ||
            { tail -40 "$work/$t.log"; echo "fuzz $t: found a crash: see test/fuzz/regress/$t/"
              found="$found $t"; }
        grep -E '^stat::number_of_executed_units|^Done' "$work/$t.log" | tail -2
    done
    [ -z "$found" ] || { echo "fuzz: crashes in$found"; exit 1; } ;;
*) echo "usage: run.sh check|fuzz ..." >&2; exit 2 ;;
esac

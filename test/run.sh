#!/bin/sh
# Runs one test program in a temporary directory of its own, its working directory and
# TMPDIR, removed afterwards: the files a test writes (checkpoints, CSVs, surrogates)
# never meet another test's under make -j, nor land in the source tree.
# Usage: run.sh [WRAPPER ARGS...] PROGRAM    (e.g. run.sh valgrind -q build/test/test_sgc)
set -u
[ $# -ge 1 ] || { echo "usage: run.sh [WRAPPER...] PROGRAM" >&2; exit 2; }
T=$(mktemp -d "${TMPDIR:-/tmp}/viv-test.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
trap 'exit 130' INT TERM
what="${VIV_TEST_TIER:+VIV_TEST_TIER=$VIV_TEST_TIER }$*"
# The program is the last argument; it runs from $T, so make it absolute.
n=$#
i=0
for a; do
    i=$((i + 1))
    if [ $i -eq $n ]; then
        case $a in /*) ;; *) a=$(pwd)/$a ;; esac
    fi
    set -- "$@" "$a"
done
shift $n
echo "== $what"
(cd "$T" && TMPDIR=$T "$@")

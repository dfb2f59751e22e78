#!/bin/sh
# make demo-riser-calibration: the seed's method on the Delta Flume riser
# (docs/riser-calibration.md) into OUT.
# Usage: demo.sh NP BINDIR OUT [riser-calibrate options...]
#   NP empty: build/bin/riser-calibrate over OpenMP threads (the machine's cores);
#   NP = n:   build/bin/riser-calibrate-mpi under mpirun -n n, one thread per rank.
# Then OUT/index.md (index.sh).  Every file the program writes goes through the atomic writer;
# index.md is written beside and renamed.
set -eu
NP=$1
BIN=${2:?usage: demo.sh NP BINDIR OUT}
OUT=${3:?usage: demo.sh NP BINDIR OUT}
shift 3
HERE=$(dirname "$0")
DATA=$HERE/../data
mkdir -p "$OUT"
start=$(date +%s.%N)
if [ -n "$NP" ]; then
    [ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    OMP_NUM_THREADS=1 mpirun -n "$NP" "$BIN/riser-calibrate-mpi" \
        --cases "$DATA/delta_flume_cases.csv" --data "$DATA/delta_flume_training.csv" \
        --out "$OUT" "$@"
else
    "$BIN/riser-calibrate" --cases "$DATA/delta_flume_cases.csv" \
        --data "$DATA/delta_flume_training.csv" --out "$OUT" "$@"
fi
end=$(date +%s.%N)
total=$(echo "$start $end" | awk '{ printf "%.1f", $2 - $1 }')
sh "$HERE/index.sh" "$OUT" "$total" >"$OUT/index.md.tmp$$"
mv "$OUT/index.md.tmp$$" "$OUT/index.md"
echo "demo-riser-calibration: $OUT/index.md ($total s)"

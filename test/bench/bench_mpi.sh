#!/bin/sh
# make bench-mpi (docs/scaling.md): test/bench/bench_mpi.c under mpirun -n 1, then -n 2, one
# OpenMP thread per rank; the -n 2 run compares its results, bit for bit, with the -n 1 run's
# and times 1 and 2 ranks side by side.  Then sim_schedule replays the per-task costs that the
# -n 1 run measured, to set the simulated schedule beside the measured one.
# Usage: bench_mpi.sh BENCH_MPI SIM_SCHEDULE OUTDIR  (BENCH_MPI_REPS: repetitions, default 3;
# BENCH_MPIRUN_FLAGS: more mpirun options, e.g. --bind-to none)
set -eu
BENCH=${1:?usage: bench_mpi.sh BENCH_MPI SIM_SCHEDULE OUTDIR}
SIM=${2:?usage: bench_mpi.sh BENCH_MPI SIM_SCHEDULE OUTDIR}
OUT=${3:?usage: bench_mpi.sh BENCH_MPI SIM_SCHEDULE OUTDIR}
mkdir -p "$OUT"
# Open MPI refuses root unless told (CI runs as root).
[ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "bench-mpi: $(nproc --all) cores, $(uptime)"
export OMP_NUM_THREADS=1
mpirun -n 1 --oversubscribe --mca btl self,vader ${BENCH_MPIRUN_FLAGS:-} "$BENCH" --write "$OUT/ref.txt" \
    --costs "$OUT/costs.txt"
mpirun -n 2 --oversubscribe --mca btl self,vader ${BENCH_MPIRUN_FLAGS:-} "$BENCH" --read "$OUT/ref.txt"
echo
echo "bench-mpi: the per-task costs measured by the -n 1 run ($OUT/costs.txt), replayed by"
echo "sim_schedule (no communication cost):"
"$SIM" --ranks 1,2,8 "$OUT/costs.txt"
echo "bench-mpi: done, $(uptime)"

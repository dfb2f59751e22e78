#!/bin/sh
# make scaling (docs/scaling.md): the scaling evidence.  Measures the task costs of three
# workloads on this machine and replays them through test/bench/sim_schedule.c at 1, 2, 8,
# 64 and 1024 ranks, static and dynamic (lib/mpi/farm.c) scheduling:
#   A  figure 8's calibrations: the per-point times of a full `viv study` (its index.md),
#      as whole chains (viv_mpi_mcmc_run_many) and as blocks (viv_mpi_mcmc_run per point);
#   B  figure 4's forward UQ: one timed run per U_r (scaling_probe fig4);
#   C  a 9-parameter adaptive collocation of the riser: one timed riser run (case 5 of
#      make demo-riser, default settings) times the batch sizes of 9-D dimension-adaptive
#      runs (scaling_probe sgc9).
# Usage: scaling.sh BUILD OUTDIR [STUDY_DIR]   (STUDY_DIR: a finished `viv study --out`,
# reused instead of running the study, about 2.5 minutes on 2 idle cores)
set -eu
B=${1:?usage: scaling.sh BUILD OUTDIR [STUDY_DIR]}
OUT=${2:?usage: scaling.sh BUILD OUTDIR [STUDY_DIR]}
STUDY=${3:-}
mkdir -p "$OUT"
SIM=$B/bench/sim_schedule
PROBE=$B/bench/scaling_probe
echo "scaling: $(nproc --all) cores, $(uptime)"

# Wall and user+system CPU seconds of a command, into the shell variables WALL, CPU.
timed() {
    if [ -x /usr/bin/time ]; then
        /usr/bin/time -f "%e %U %S" -o "$OUT/time.txt" "$@"
        read -r WALL u s < "$OUT/time.txt"
        CPU=$(awk -v u="$u" -v s="$s" 'BEGIN { printf "%.2f", u + s }')
    else
        t0=$(date +%s.%N)
        "$@"
        WALL=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
        CPU=nan
    fi
}

# ---- A: figure 8
if [ -z "$STUDY" ]; then
    STUDY=$OUT/study
    echo "scaling: viv study --out $STUDY ..."
    timed "$B/bin/viv" study --out "$STUDY" > "$OUT/study.log" 2>&1
    echo "scaling: the study took $WALL s wall, $CPU s CPU; $(uptime)"
fi
# The study's threads (OpenMP's default: the cores), and how many ran figure 6's point (6.4,
# calibrated alone, its 4 chains over the threads); figure 8's other points ran one per thread.
T=${OMP_NUM_THREADS:-$(nproc)}
awk -v T="$T" -F'|' '
    /^## Calibration per point/ { on = 1 }
    on && $3 ~ /CD0/ {
        ur = $2 + 0; t = $(NF - 1) + 0
        th = ur == 6.4 ? (T < 4 ? T : 4) : 1
        n++; u[n] = ur; c[n] = t * th / 4; p[n] = t
    }
    END {
        if (n == 0) { print "scaling: no per-point times in the study index.md" > "/dev/stderr"; exit 1 }
        # costliest first (the order of viv_mpi_mcmc_run_many: m[0] first)
        for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (c[j] > c[i]) {
            x = c[i]; c[i] = c[j]; c[j] = x; x = u[i]; u[i] = u[j]; u[j] = x; x = p[i]; p[i] = p[j]; p[j] = x }
        printf "# figure 8: per-point wall seconds from the study index.md (threads %d); chain = point x threads / 4\n", T
        printf "case,A_fig8_many,often,figure 8 under viv_mpi_mcmc_run_many: %d points x 4 whole chains (10000 iterations), costliest first\n", n
        for (i = 1; i <= n; i++) printf "task,0,%.4f,4,%.2f,U_r %g\n", c[i], p[i], u[i]
        printf "case,A_fig8_blocks,often,figure 8 as %d viv_mpi_mcmc_run calls in turn: 4 chains x 100 blocks of 100 iterations each, every block a barrier\n", n
        b = 0
        for (i = 1; i <= n; i++) for (k = 0; k < 100; k++) printf "task,%d,%.6f,4\n", b++, c[i] / 100
        printf "case,A_fig8_many_16chains,often,figure 8 with 16 chains per point and the same samples kept (5000 burn-in + 1250 kept per chain: 2.5 times the work), 208 whole chains\n"
        for (i = 1; i <= n; i++) printf "task,0,%.4f,16\n", c[i] * 0.625
    }' "$STUDY/index.md" > "$OUT/fig8.txt"
grep '^#' "$OUT/fig8.txt"
grep '^task,0,.*U_r' "$OUT/fig8.txt" | awk -F, '{ printf "  U_r %-4s point %6.2f s, chain %6.3f s\n", substr($6, 5), $5, $3 }'

# ---- B: figure 4
"$PROBE" fig4 > "$OUT/fig4.txt"
grep '^#' "$OUT/fig4.txt"

# ---- C: the riser
timed "$B/bin/riser" --current 0.54 --top-tension 598 > "$OUT/riser_case5.csv"
echo "# riser case 5 (U 0.54 m/s, T_top 598 N, 80 elements, dt 2 ms, 120 s): $WALL s wall, $CPU s CPU" \
    > "$OUT/riser.txt"
COST=$CPU
[ "$COST" = nan ] && COST=$WALL
"$PROBE" sgc9 "$COST" >> "$OUT/riser.txt"
grep '^#' "$OUT/riser.txt"
awk -v c="$COST" 'BEGIN {
    printf "case,C_riser_mcmc,often,a riser calibration under viv_mpi_mcmc_run: 4 chains x 100 blocks of 10 iterations (%g s per iteration)\n", c
    for (b = 0; b < 100; b++) printf "task,%d,%.4f,4\n", b, 10 * c }' >> "$OUT/riser.txt"

"$SIM" "$OUT/fig8.txt" "$OUT/fig4.txt" "$OUT/riser.txt" | tee "$OUT/simulated.txt"
echo "scaling: $OUT/simulated.txt; $(uptime)"

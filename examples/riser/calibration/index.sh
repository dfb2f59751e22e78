#!/bin/sh
# OUT/index.md of make demo-riser-calibration (demo.sh): what each file shows, from the CSV
# files riser-calibrate wrote.  Usage: index.sh OUT TOTAL_WALL_S
set -eu
OUT=$1
TOTAL=${2:-nan}
# CSV -> markdown table, numbers to 4 significant digits
table() {
    awk -F, 'NR == 1 { s = "|"; d = "|"; for (i = 1; i <= NF; i++) { s = s " " $i " |"; d = d "---|" }
                       print s; print d; next }
             NF == 0 { next }
             { s = "|"; for (i = 1; i <= NF; i++) { v = $i
                   if (v ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/ && v ~ /[.eE]/) v = sprintf("%.4g", v)
                   s = s " " v " |" }
               print s }' "$1"
}
val() { awk -F, -v k="$1" '$1 == k { sub(/^[^,]*,/, ""); print }' "$OUT/run.csv"; }
have() { [ -f "$OUT/$1" ]; }
cat <<EOF2
# Calibrating the wake model on the Delta Flume riser

\`build/bin/riser-calibrate\` (examples/riser/calibration/, docs/riser-calibration.md): the seed's
method on a real experiment. Screening of the nine wake parameters, a Bayesian calibration of
one parameter set ($(val calibrated)) on the five measured cases 1, 3, 5, 7, 9 (max_cf_d and
max_mean_il_d, sd $(val sigma_rel) of the measured value), and the posterior-predictive runs of
every case 1–9 beside the blind prediction with the seed defaults. Cases 2, 4, 6, 8 are
validation: no measurement of them is in the repository, none enters any step.

Run: $(val mode), $(val workers) $(val parallel). Run settings (mesh, host step, run length,
measuring window): screening $(val setting_screening); calibration (surrogates, their check,
delayed acceptance, posterior-predictive runs) $(val setting_calibration); full (the blind
prediction and the check of the settings) $(val setting_full). Runs repeated at half the step
because the equilibrium iterations failed: $(val retried_runs).

## Time of each stage (times.csv)

Wall clock of this run, CPU of all threads and ranks; the whole demo (with index.md)
took $TOTAL s.

$(table "$OUT/times.csv")

## 1. Screening (screening.csv, screening_bars.csv, screening.png)

Total Sobol indices S_T of max_cf_d and max_mean_il_d at cases $(val screening_cases), every
parameter uniform over its box (low, seed default, high):
$(for p in St CL0 CD0 CDfl Ax Ay ex ey K; do printf '%s %s; ' "$p" "$(val box_$p)"; done)
by dimension-adaptive Clenshaw–Curtis collocation in 9-D (tolerance $(val screening_tol), at
most $(val screening_budget) riser runs per case; \`status\` in screening.csv says whether the
budget stopped it). \`screening.png\`: the bars below.

$(table "$OUT/screening_bars.csv")
EOF2
if have surrogate_check.csv; then
cat <<EOF2

## 2. Calibration

**Surrogates and their check** (surrogate_check.csv, surrogate_check_points.csv): per training
case, a dimension-adaptive collocation of log max_cf_d and log max_mean_il_d over the box of the
calibrated parameters (\`surrogate_caseN.sgc\`), checked against riser runs at Halton points of
the box that are not grid points; \`rmse\` (in units of the measure) is added in quadrature to
\`sigma_meas\`, giving \`sigma_total\` of the surrogate likelihood.

$(table "$OUT/surrogate_check.csv")

**Posterior** (posterior.csv, the summary format of \`viv calibrate\`): the final posterior is
the **$(val final_posterior)** one (the delayed-acceptance posterior when every split-R-hat of its
chains is below 1.1, else the surrogate DRAM's; posterior_surrogate.csv, posterior_da.csv,
chains_da.csv):

$(table "$OUT/posterior.csv")

Surrogate DRAM:

$(table "$OUT/posterior_surrogate.csv")

Delayed acceptance (exact riser runs) against the surrogate DRAM (da_compare.csv; \`z_mean\`:
the difference of the means in surrogate posterior sds):

$(table "$OUT/da_compare.csv")

Samplers (mcmc_counts.csv): \`target_runs\` are likelihood evaluations (for delayed acceptance:
exact ones, each a riser run of every training case: \`riser_runs\`), \`screened_out\` the
iterations the surrogate stopped, \`exact_stage_accept\` the share of screened moves the exact
stage kept.

$(table "$OUT/mcmc_counts.csv")

Correlations (posterior_correlation.csv):

$(table "$OUT/posterior_correlation.csv")

\`posterior.png\`: the densities (surrogate DRAM and delayed acceptance) and the pairs of the
final posterior's samples (posterior_density.csv, posterior_samples.csv).

**One parameter set for amplitude and drag?** (fit_compare.csv) The surrogate calibration on
both measures, on max_cf_d alone and on max_mean_il_d alone (posterior_cf_only.csv,
posterior_il_only.csv); at each posterior mean the surrogates' prediction of the training cases
and its residual \`z\` in measurement sds:

$(table "$OUT/fit_compare.csv")
EOF2
fi
if have prediction.csv; then
cat <<EOF2

## 3. Prediction (prediction.csv, prediction_modes.csv, prediction_draws.csv, prediction.png)

Every case at $(awk -F, 'NR > 1 { n++ } END { print n }' "$OUT/prediction_draws.csv" | awk -v c="$(awk -F, 'NR > 1' "$OUT/cases.csv" | wc -l)" '{ print $1 / c }') posterior draws
(calibration setting): the most probable dominant cross-flow mode and its probability, the mean
and the 95 % band of max_cf_d and max_mean_il_d; the blind prediction (seed defaults, full
setting: the numbers of make demo-riser). \`role\` (cases.csv): training cases were measured and
used; validation cases are predicted blind.

$(awk -F, 'NR == FNR { if (FNR > 1) role[$1] = $4; next } FNR == 1 { print "role," $0; next }
          { print role[$1] "," $0 }' "$OUT/cases.csv" "$OUT/prediction.csv" >"$OUT/.pred_role.csv"
  table "$OUT/.pred_role.csv"; rm -f "$OUT/.pred_role.csv")

Measured (training cases; cases.csv): $(awk -F, 'NR > 1 && $4 == "training" { printf "case %s: mode %d, max_cf_d %s, max_mean_il_d %s; ", $1, $5, $6, $7 }' "$OUT/cases.csv")

\`prediction.png\`: max_cf_d, max_mean_il_d and the dominant mode along the case axis:
calibrated (mean and 95 % band), blind, measured ± 12 %; validation cases shaded.

**The run settings against the full one** (settings.csv): every case at the seed defaults and at
the posterior mean, at the screening, calibration and full settings; the largest relative
difference from the full setting over the nine cases:

$(awk -F, 'NR > 1 && $3 != "full" { k = $2 " / " $3; a = $12 < 0 ? -$12 : $12; b = $13 < 0 ? -$13 : $13
           if (a > cf[k]) cf[k] = a; if (b > il[k]) il[k] = b; if ($8 != md[$1 "," $2]) {} }
           NR > 1 && $3 == "full" { md[$1 "," $2] = $8 }
           END { for (k in cf) printf "| %s | %.2f %% | %.2f %% |\n", k, 100 * cf[k], 100 * il[k] }' \
  "$OUT/settings.csv" | sort -r | sed '1i | point / setting | max_cf_d | max_mean_il_d |\n|---|---|---|')

Dominant mode different from the full setting's: $(awk -F, 'NR > 1 && $3 == "full" { m[$1 "," $2] = $8 } NR > 1 { r[NR] = $0 }
  END { n = 0; for (i in r) { split(r[i], f, ","); if (f[3] != "full" && f[8] != m[f[1] "," f[2]]) { printf "case %s %s %s (%s against %s); ", f[1], f[2], f[3], f[8], m[f[1] "," f[2]]; n++ } } if (!n) print "none." }' "$OUT/settings.csv")
EOF2
fi
cat <<EOF2

## Files

run.csv (the settings of this run), times.csv, screening*.csv, surrogate_case*.sgc,
surrogate_check*.csv, posterior*.csv, chains_da.csv, mcmc_counts.csv, fit_compare.csv,
prediction*.csv, settings.csv, cases.csv, and the PNG plots (gnuplot): screening.png,
posterior.png, prediction.png.
EOF2

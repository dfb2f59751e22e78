#!/bin/sh
# examples/line/calibration/lcal.py --quick end to end (make check-line-calibration,
# docs/line-calibration.md):
# - a known answer: synthetic NDP and Delta Flume measurements made by the hosts at known wake
#   parameters (coarse, short runs), calibrated with the model-error term: lcal.py exits 1
#   unless every calibrated parameter's 95 % interval holds its true value;
# - every file is written, prediction.csv with the issue's columns in order and one row per
#   speed, its bands ordered (q025 <= mean <= q975), scr_prediction.csv with each profile
#   column three times; usage errors exit 2, a run-time failure 1, each with a message.
# Usage: line-calibration.sh BINDIR PYTHON      (about a minute on 2 idle cores)
set -u
BIN=${1:?usage: line-calibration.sh BINDIR PYTHON}
PY=${2:?usage: line-calibration.sh BINDIR PYTHON}
LCAL=examples/line/calibration/lcal.py
T=$(mktemp -d "${TMPDIR:-/tmp}/line-cal.XXXXXX") || exit 2
trap 'rm -rf "$T"' EXIT
fail=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1" >&2; fail=1; }

for spec in "2|--np -1" "2|--bogus" "1|--quick --bin $T/nowhere --out $T/x"; do
    want=${spec%%|*}
    # shellcheck disable=SC2086
    "$PY" "$LCAL" ${spec#*|} >"$T/o" 2>"$T/e"
    rc=$?
    if [ $rc = "$want" ] && [ -s "$T/e" ]; then ok "exit $want: ${spec#*|}"
    else bad "${spec#*|}: exit $rc (want $want), message '$(head -c 200 "$T/e")'"; fi
done

if "$PY" "$LCAL" --quick --bin "$BIN" --out "$T/out" >"$T/log" 2>&1; then
    ok "the synthetic truth is recovered: $(grep -c ': ok$' "$T/log") parameters"
else
    bad "lcal.py --quick: $(tail -n 8 "$T/log")"
fi
O=$T/out
for f in settings transfer screening surrogate_check posterior one_or_two coverage \
    delayed_acceptance prediction scr_prediction delta_flume_prediction; do
    [ -s "$O/$f.csv" ] || bad "$f.csv missing"
done
[ -s "$O/index.md" ] || bad "index.md missing"
want="U,role,strain_cf_fund_max_mean,strain_cf_fund_max_q025,strain_cf_fund_max_q975,sigma_cf_d_mean,sigma_cf_d_q025,sigma_cf_d_q975,sigma_il_d_mean,sigma_il_d_q025,sigma_il_d_q975,f_cf_hz_mean,f_cf_hz_q025,f_cf_hz_q975,transfer_strain_cf_fund_max,transfer_sigma_cf_d,transfer_f_cf_hz,blind_strain_cf_fund_max,blind_sigma_cf_d,blind_f_cf_hz"
[ "$(head -1 "$O/prediction.csv")" = "$want" ] && ok "prediction.csv columns" ||
    bad "prediction.csv header: $(head -1 "$O/prediction.csv")"
awk -F, 'NR > 1 { n++; if ($2 != "training" && $2 != "validation") bad = 1
                  for (c = 3; c <= 12; c += 3) if (!($c + 0 > 0) || $(c + 1) > $c || $c > $(c + 2)) bad = 1 }
         END { exit !(n == 5 && !bad) }' "$O/prediction.csv" &&
    ok "prediction.csv: 5 speeds, positive means inside their bands" ||
    bad "prediction.csv rows: $(cat "$O/prediction.csv")"
awk -F, 'NR == 1 { if ($1 != "s_m") bad = 1
                   for (i = 2; i <= NF; i += 3) {
                       b = $i; sub(/_mean$/, "", b)
                       if ($i != b "_mean" || $(i + 1) != b "_q025" || $(i + 2) != b "_q975") bad = 1 } }
         END { exit bad }' "$O/scr_prediction.csv" && ok "scr_prediction.csv columns" ||
    bad "scr_prediction.csv header: $(head -1 "$O/scr_prediction.csv")"
for w in ndp delta_flume joint; do
    grep -q "^$w,CL0," "$O/posterior.csv" || bad "posterior.csv: no $w calibration"
done
[ $fail = 0 ] && echo "line-calibration: all passed"
exit $fail

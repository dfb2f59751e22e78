#!/usr/bin/python3
"""One wake for two risers: the Delta Flume calibration carried to the NDP riser, a
calibration with a model-error term on NDP's training speeds, one parameter set or two,
and the prediction of every NDP speed and of the catenary riser (docs/line-calibration.md).

    PYTHONPATH=lib/python VIV_LIBRARY=build/lib/libviv.so.0 /usr/bin/python3 \\
        examples/line/calibration/lcal.py [--quick] [--out DIR] [--bin DIR] [--np N]

--quick: synthetic measurements at known parameters on coarse, short runs (make check):
the calibration must recover them within its 95 % band (exit 1 if not).  --np N: the line
host's runs under `mpirun -n N line-mpi --batch`.  Exit 2 on a usage error, 1 on a failure.
"""

import argparse
import csv
import math
import os
import sys
import time
import warnings
from types import SimpleNamespace as Plan

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import experiments as E  # noqa: E402
import likelihood as L  # noqa: E402
import posterior as P  # noqa: E402
import report  # noqa: E402
import surrogate as S  # noqa: E402
from runs import Runner, RunError  # noqa: E402

import viv  # noqa: E402


# The sizes of each stage (full: the demo; quick: make check).
FULL = Plan(level=2, screen_speeds=[0.5, 1.3, 2.1], screen_budget=80, n_transfer=12,
            chains=4, iters=20000, da_chains=2, da_iters=500, da_cap=20, n_pred=12,
            loo_samples=4000, check_speeds=[0.5, 1.3, 2.1])
QUICK = Plan(level=2, screen_speeds=[0.5], screen_budget=25, n_transfer=3,
             chains=2, iters=3000, da_chains=1, da_iters=40, da_cap=3, n_pred=3,
             loo_samples=1000, check_speeds=[])
# The synthetic truth of --quick: inside the box, away from the seed.
TRUTH = {"CL0": 0.45, "CD0": 0.08, "K": 0.7, "Ay": 14.0, "St": 0.19}
SEEDS = {"dram": 19001, "da": 19002, "noise": 19003, "start": 19004}
# St stays in the calibrated set when its total index reaches this (fixed before the run).
ST_KEEP = 0.05


def write_csv(path, header, rows):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            w.writerow([f"{x:.6g}" if isinstance(x, float) else x for x in r])
    os.replace(tmp, path)


class Study:
    def __init__(self, args):
        self.quick = args.quick
        self.set = E.QUICK if args.quick else E.FULL
        self.plan = QUICK if args.quick else FULL
        self.out = args.out
        os.makedirs(self.out, exist_ok=True)
        self.run = Runner(args.bin, self.out, args.np)
        self.times = []
        self.rng = np.random.default_rng(SEEDS["noise"])

    # ------------------------------------------------------------------ runs
    def ndp(self, pairs):
        """Line-host summaries at (U, theta dict) pairs (the wake parameters not given at
        the seed's)."""
        return self.run.line([(E.NDP_CASE, self.set.ndp_sets(U, th)) for U, th in pairs])

    def ndp_log(self, pairs, names=E.NDP_OUT):
        rows = self.ndp(pairs)
        y = np.array([E.ndp_outputs(r, names) for r in rows])
        if not np.all(np.isfinite(y) & (y > 0)):
            bad = [p for p, v in zip(pairs, y) if not np.all(np.isfinite(v) & (v > 0))]
            raise RunError(f"a line-host run gave a non-positive output at {bad[0]}")
        return np.log(y)

    def df_log(self, pairs):
        """Riser runs at (case row, theta dict) pairs: log max_cf_d, log max_mean_il_d."""
        jobs = [(dict(self.set.riser_opts, current=c["current"],
                      **{"top-tension": c["top_tension"]}), th) for c, th in pairs]
        return np.log(np.array([E.df_outputs(r) for r in self.run.riser(jobs)]))

    def stage(self, name, fn):
        t0, u0, n0 = time.time(), len(self.run.used), sum(self.run.count.values())
        print(f"line-calibration: {name} ...", flush=True)
        fn()
        dt = time.time() - t0
        c = self.run.cost(u0)
        made = sum(self.run.count.values()) - n0
        self.times.append((name, dt, c["line"][0], c["riser"][0],
                           c["line"][1] + c["riser"][1], made))
        print(f"line-calibration: {name}: {dt:.0f} s wall, {c['line'][0]} line-host and "
              f"{c['riser'][0]} riser runs ({made} made now), "
              f"{c['line'][1] + c['riser'][1]:.0f} CPU-s of runs", flush=True)

    # ------------------------------------------------------------------ data
    def data(self):
        """The measurements: the training files, or (quick) synthetic ones at TRUTH."""
        self.df_cases = [c for c in E.df_data()
                         if self.set.df_cases is None or int(c["case"]) in self.set.df_cases]
        if not self.quick:
            self.meas = E.ndp_data()
            self.df_meas = {int(c["case"]): c for c in self.df_cases}
            return
        th = dict(TRUTH)
        y = np.exp(self.ndp_log([(U, th) for U in self.set.training]))
        self.meas = {}
        for U, v in zip(self.set.training, y):
            row = {"U": U}
            for k, n in enumerate(E.NDP_OUT):
                se = E.eps_log(E.NDP_EPS.get(n, ("rel", 0.03)), v[k])
                row[n] = v[k] * math.exp(se * self.rng.standard_normal())
            self.meas[U] = row
        yd = np.exp(self.df_log([(c, th) for c in self.df_cases]))
        self.df_meas = {}
        for c, v in zip(self.df_cases, yd):
            row = dict(c)
            for k, n in enumerate(E.DF_OUT):
                row[n] = v[k] * math.exp(E.DF_EPS[n][1] * self.rng.standard_normal())
            self.df_meas[int(c["case"])] = row

    # ------------------------------------------------------------------ 0. settings
    def settings(self):
        """The seed at every speed at the calibration setting, against the validation's
        setting (docs/validation.md, run 2): the blind prediction and the settings check."""
        seed = self.ndp([(U, {}) for U in self.set.speeds])
        self.blind = {U: r for U, r in zip(self.set.speeds, seed)}
        rows = []
        if not self.quick:
            full = {round(r["U"], 1): r for r in E.read_csv(E.VALIDATION)
                    if r["params"] == "seed"}
            for U in self.set.speeds:
                for n in E.NDP_OUT + ["dominant_mode_cf"]:
                    a, b = self.blind[U][n], full[U][n]
                    rows.append([U, n, a, b, (a - b) / b])
            self.blind = full
        write_csv(os.path.join(self.out, "settings.csv"),
                  ["U", "output", "calibration_setting", "full_setting", "relative"], rows)

    # ------------------------------------------------------------------ 1. transfer
    def transfer(self):
        """The Delta Flume posterior's draws (St at the seed's) through NDP at every speed."""
        post = E.read_csv(E.DF_POSTERIOR)
        if len(post) < self.plan.n_transfer:
            raise RunError(f"{E.DF_POSTERIOR}: {len(post)} draws, the transfer takes "
                           f"{self.plan.n_transfer}")
        pick = np.linspace(0, len(post) - 1, self.plan.n_transfer).round().astype(int)
        draws = [{k: post[i][k] for k in ("CL0", "CD0", "K", "Ay")} for i in pick]
        y = np.exp(self.ndp_log([(U, d) for U in self.set.speeds for d in draws]))
        y = y.reshape(len(self.set.speeds), len(draws), len(E.NDP_OUT))
        self.transfer_draws = draws
        self.transfer_y = {U: y[i] for i, U in enumerate(self.set.speeds)}
        rows = []
        for U in self.set.speeds:
            v = self.transfer_y[U]
            m = self.meas.get(U, {})
            r = [U, "training" if U in self.set.training else "validation"]
            for k, n in enumerate(E.NDP_OUT):
                r += [float(np.mean(v[:, k])), float(np.quantile(v[:, k], 0.025)),
                      float(np.quantile(v[:, k], 0.975)), m.get(n, math.nan)]
            rows.append(r)
        hdr = ["U", "role"]
        for n in E.NDP_OUT:
            hdr += [f"{n}_mean", f"{n}_q025", f"{n}_q975", f"{n}_measured"]
        write_csv(os.path.join(self.out, "transfer.csv"), hdr, rows)

    # ------------------------------------------------------------------ 2. screening
    def screening(self):
        names = E.SCREEN_NAMES
        lo = [E.SCREEN_BOX[n][0] for n in names]
        hi = [E.SCREEN_BOX[n][1] for n in names]
        outs = ["strain_cf_fund_max", "sigma_cf_d", "f_cf_hz"]

        def run(U, p):
            return self.ndp_log([(U, dict(zip(names, q))) for q in p], outs)

        res = S.screen(self.plan.screen_speeds, names, lo, hi, len(outs), run,
                       self.plan.screen_budget)
        rows = []
        st_max = 0.0
        for U, (s1, st, npts) in res.items():
            for k, o in enumerate(outs):
                for i, n in enumerate(names):
                    rows.append([U, o, n, float(s1[k, i]), float(st[k, i]), npts])
                st_max = max(st_max, float(st[k, names.index("St")]))
        write_csv(os.path.join(self.out, "screening.csv"),
                  ["U", "output", "param", "first_order", "total", "runs"], rows)
        self.keep_st = st_max >= ST_KEEP
        self.names = ["CL0", "CD0", "K", "Ay"] + (["St"] if self.keep_st else [])
        self.st_max = st_max

    # ------------------------------------------------------------------ 3. surrogates
    def surrogates(self):
        lo = [E.CAL_BOX[n][0] for n in self.names]
        hi = [E.CAL_BOX[n][1] for n in self.names]
        self.lo, self.hi = np.array(lo), np.array(hi)
        self.sur = S.Surrogates(self.set.training, self.names, lo, hi, len(E.NDP_OUT),
                                self.plan.level)
        cases = [int(c["case"]) for c in self.df_cases]
        self.df_sur = S.Surrogates(cases, self.names, lo, hi, len(E.DF_OUT), self.plan.level)
        pts = self.sur.points()
        th = [dict(zip(self.names, p)) for p in pts]

        def by_site(sites, y):  # the runs' rows, site-major, as the surrogates' values
            return {(s, S._key(p)): y[i * len(pts) + j]
                    for i, s in enumerate(sites) for j, p in enumerate(pts)}

        y = self.ndp_log([(U, t) for U in self.set.training for t in th])
        self.sur.load(by_site(self.set.training, y))
        y = self.df_log([(c, t) for c in self.df_cases for t in th])
        self.df_sur.load(by_site(cases, y))
        rows = []
        for exp, sur, outs in (("ndp", self.sur, E.NDP_OUT), ("delta_flume", self.df_sur,
                                                              E.DF_OUT)):
            for k, o in enumerate(outs):
                rows.append([exp, o, float(sur.rms[S.RULES[0]][k]),
                             float(sur.rms[S.RULES[1]][k]), sur.rule[k]])
        write_csv(os.path.join(self.out, "surrogate_check.csv"),
                  ["experiment", "output", "rms_log_error_clenshaw_curtis",
                   "rms_log_error_local_linear", "rule"], rows)
        self.grid_points = len(pts)

    # ------------------------------------------------------------------ 4. calibration
    def units(self, which):
        """The data units and the model-error names of calibration `which`: ndp,
        delta_flume or joint."""
        units, sm_names = [], []
        if which in ("ndp", "joint"):
            j0 = len(sm_names)
            sm_names += [f"sm_{n}" for n in E.NDP_FIT]
            for U in self.set.training:
                m = self.meas[U]
                obs, se2, idx = [], [], []
                for k, n in enumerate(E.NDP_OUT):
                    v = m.get(n, math.nan)
                    fitted = n in E.NDP_FIT and np.isfinite(v)
                    obs.append(math.log(v) if fitted else math.nan)
                    se2.append(E.eps_log(E.NDP_EPS[n], v) ** 2 if fitted else 0.0)
                    idx.append(j0 + E.NDP_FIT.index(n) if n in E.NDP_FIT else -1)
                units.append(("ndp", L.Unit(U, obs, se2, idx)))
        if which in ("delta_flume", "joint"):
            j0 = len(sm_names)
            sm_names += [f"sm_df_{n}" for n in E.DF_OUT]
            for c in self.df_cases:
                m = self.df_meas[int(c["case"])]
                obs = [math.log(m[n]) for n in E.DF_OUT]
                se2 = [E.DF_EPS[n][1] ** 2 for n in E.DF_OUT]
                units.append(("delta_flume", L.Unit(int(c["case"]), obs, se2,
                                                    [j0, j0 + 1])))
        return units, sm_names

    def sur_lm(self, exp, u, theta):
        s = self.sur if exp == "ndp" else self.df_sur
        return s.eval(u.site, theta)[0], s.var[u.site]

    def unit_lls(self, units, z, lms=None):
        p = len(self.names)
        theta, sm = L.split(z, p)
        out = []
        for i, (exp, u) in enumerate(units):
            lm, var = self.sur_lm(exp, u, theta) if lms is None else (lms[i], 0.0)
            out.append(L.unit_loglik(u, lm, sm, var))
        return out

    def calibrate_one(self, which):
        units, sm_names = self.units(which)
        names = self.names + sm_names
        p = len(self.names)
        lo = np.concatenate([self.lo, np.full(len(sm_names), L.LOG_SM_RANGE[0])])
        hi = np.concatenate([self.hi, np.full(len(sm_names), L.LOG_SM_RANGE[1])])
        rng = np.random.default_rng(SEEDS["start"])
        starts = [np.concatenate([self.lo + (self.hi - self.lo) * rng.uniform(0.3, 0.7, p),
                                  np.full(len(sm_names), math.log(0.2))])
                  for _ in range(self.plan.chains)]
        cov = np.diag((0.02 * (hi - lo)) ** 2)

        def ll(z):
            return sum(self.unit_lls(units, z))

        ch = P.dram(ll, names, lo, hi, self.plan.chains, self.plan.iters, SEEDS["dram"],
                    starts, cov)
        ch.units, ch.lo, ch.hi = units, lo, hi
        return ch

    def calibration(self):
        self.cal = {w: self.calibrate_one(w) for w in ("ndp", "delta_flume", "joint")}
        # leave one unit out, from each posterior's samples (thinned)
        for w, ch in self.cal.items():
            zs = ch.samples[np.linspace(0, len(ch.samples) - 1,
                                        min(self.plan.loo_samples, len(ch.samples))).astype(int)]
            ll = np.array([self.unit_lls(ch.units, z) for z in zs])
            elpd, wts = L.loo(ll)
            ch.loo_z, ch.loo_elpd, ch.loo_w = zs, elpd, wts
        rows, self.decision = [], {}
        for exp, sep in (("ndp", "ndp"), ("delta_flume", "delta_flume")):
            a = self.cal["joint"]
            ia = [i for i, (e, _) in enumerate(a.units) if e == exp]
            ej, es = a.loo_elpd[ia], self.cal[sep].loo_elpd
            d = ej - es
            se = math.sqrt(len(d)) * float(np.std(d, ddof=1)) if len(d) > 1 else math.inf
            self.decision[exp] = (float(ej.sum()), float(es.sum()), float(d.sum()), se)
            rows.append([exp, float(ej.sum()), float(es.sum()), float(d.sum()), se, len(d)])
        write_csv(os.path.join(self.out, "one_or_two.csv"),
                  ["experiment", "elpd_loo_joint", "elpd_loo_separate", "difference",
                   "se_difference", "units"], rows)
        # the rule fixed in advance: the joint set unless it loses on either experiment by
        # more than two standard errors of the difference
        self.joint_ok = all(d > -2 * se for _, _, d, se in self.decision.values())
        self.recommended = "joint" if self.joint_ok else "ndp"
        self.coverage()
        self.write_posteriors()

    def coverage(self):
        """The bands of the NDP training speeds, each from the posterior that left it out."""
        rows = []
        p = len(self.names)
        for w in ("ndp", "joint"):
            ch = self.cal[w]
            for i, (exp, u) in enumerate(ch.units):
                if exp != "ndp":
                    continue
                lms = np.array([self.sur.eval(u.site, L.split(z, p)[0])[0] for z in ch.loo_z])
                sms = np.exp(ch.loo_z[:, p:])
                for k, n in enumerate(E.NDP_OUT):
                    if not u.fit[k]:
                        continue
                    var = sms[:, u.sm[k]] ** 2 + u.se2[k] + self.sur.var[u.site][k]
                    mean, (q1, q2) = L.mixture_quantiles(lms[:, k], var, ch.loo_w[i])
                    y = math.exp(u.obs[k])
                    rows.append([w, u.site, n, y, mean, q1, q2, int(q1 <= y <= q2)])
        self.coverage_rows = rows
        write_csv(os.path.join(self.out, "coverage.csv"),
                  ["calibration", "U", "output", "measured", "loo_mean", "loo_q025",
                   "loo_q975", "covered"], rows)

    def write_posteriors(self):
        rows = []
        for w, ch in self.cal.items():
            for i, n in enumerate(ch.names):
                s = ch.summary[i]
                tr = (lambda x: math.exp(x)) if n.startswith("sm_") else (lambda x: x)
                v = ch.samples[:, i]
                rows.append([w, n, float(np.mean([tr(x) for x in v])), float(np.std(
                    [tr(x) for x in v])), tr(s["q025"]), tr(s["q975"]), s["ess"], s["rhat"],
                    int(w == self.recommended)])
        write_csv(os.path.join(self.out, "posterior.csv"),
                  ["calibration", "param", "mean", "sd", "q025", "q975", "ess", "rhat",
                   "recommended"], rows)
        # each chain's mean (after burn-in): where R-hat is large, where the chains settled
        rows = [[w, k, n, float(math.exp(x) if n.startswith("sm_") else x)]
                for w, ch in self.cal.items() for k, m in enumerate(ch.chain_means)
                for n, x in zip(ch.names, m)]
        write_csv(os.path.join(self.out, "posterior_chains.csv"),
                  ["calibration", "chain", "param", "mean"], rows)

    # ------------------------------------------------------------------ 5. delayed acceptance
    def delayed_acceptance(self):
        ch = self.cal[self.recommended]
        p = len(self.names)
        units = ch.units

        def exact(z):
            theta = dict(zip(self.names, L.split(z, p)[0]))
            lms = []
            ndp_units = [u for e, u in units if e == "ndp"]
            yn = self.ndp_log([(u.site, theta) for u in ndp_units]) if ndp_units else []
            cases = {int(c["case"]): c for c in self.df_cases}
            df_units = [u for e, u in units if e == "delta_flume"]
            yd = self.df_log([(cases[u.site], theta) for u in df_units]) if df_units else []
            it_n, it_d = iter(yn), iter(yd)
            for e, u in units:
                lms.append(next(it_n) if e == "ndp" else next(it_d))
            return sum(self.unit_lls(units, z, lms))

        def screen(z):
            return sum(self.unit_lls(units, z))

        rng = np.random.default_rng(SEEDS["da"])
        starts = [ch.samples[i] for i in rng.choice(len(ch.samples), self.plan.da_chains)]
        cov = np.cov(ch.samples.T) * 2.38 ** 2 / ch.samples.shape[1]
        self.da = P.delayed(exact, screen, ch.names, ch.lo, ch.hi, self.plan.da_chains,
                            self.plan.da_iters, SEEDS["da"], starts, cov, self.plan.da_cap)
        # the final posterior: the delayed-acceptance one when it ran to its end and mixed,
        # else (the cap bound) the surrogate one
        self.da_final = (not self.da.stopped) and self.da.rhat_max() < 1.1
        self.final = self.da if self.da_final else ch
        sc = self.da.screen or [{}]
        rows = [[k, sum(s.get(k, 0) for s in sc)] for k in sc[0]]
        # the exact stage's verdict on the moves the surrogate let through
        rows += [[k, sum(c[k] for c in self.da.counts)] for k in ("accepted1", "accepted2")]
        rows += [["exact_calls", self.da.exact_calls], ["cap", self.plan.da_cap],
                 ["iterations_per_chain", self.da.iterations],
                 ["cap_bound", int(self.da.stopped)], ["final", "delayed_acceptance" if
                                                       self.da_final else "surrogate"]]
        write_csv(os.path.join(self.out, "delayed_acceptance.csv"), ["item", "value"], rows)
        p = len(self.names)
        write_csv(os.path.join(self.out, "posterior_samples.csv"), self.final.names,
                  [[f"{x:.17g}" for x in z[:p]] + [f"{math.exp(x):.17g}" for x in z[p:]]
                   for z in self.final.samples])  # every digit: a draw can be re-run

    # ------------------------------------------------------------------ 6. prediction
    def draws(self, ch, n):
        p = len(self.names)
        idx = np.linspace(0, len(ch.samples) - 1, n).round().astype(int)
        return [ch.samples[i] for i in idx], p

    def prediction(self):
        zs, p = self.draws(self.final, self.plan.n_pred)
        th = [dict(zip(self.names, z[:p])) for z in zs]
        sm = np.exp(np.array([z[p:p + len(E.NDP_FIT)] for z in zs]))
        y = np.exp(self.ndp_log([(U, t) for U in self.set.speeds for t in th]))
        y = y.reshape(len(self.set.speeds), len(th), len(E.NDP_OUT))
        rows, self.pred = [], {}
        outs = ["strain_cf_fund_max", "sigma_cf_d", "sigma_il_d", "f_cf_hz"]
        tcol = ["strain_cf_fund_max", "sigma_cf_d", "f_cf_hz"]  # the transfer and blind columns
        for i, U in enumerate(self.set.speeds):
            r = [U, "training" if U in self.set.training else "validation"]
            for n in outs:
                k = E.NDP_OUT.index(n)
                v = y[i, :, k]
                var = sm[:, E.NDP_FIT.index(n)] ** 2 + np.array(
                    [E.eps_log(E.NDP_EPS[n], x) ** 2 for x in v])
                mean, (q1, q2) = L.mixture_quantiles(np.log(v), var)
                self.pred[U, n] = (mean, q1, q2)
                r += [mean, q1, q2]
            for n in tcol:
                r.append(float(np.mean(self.transfer_y[U][:, E.NDP_OUT.index(n)])))
            for n in tcol:
                r.append(self.blind[U][n])
            rows.append(r)
        hdr = ["U", "role"]
        for n in outs:
            hdr += [f"{n}_mean", f"{n}_q025", f"{n}_q975"]
        hdr += [f"transfer_{n}" for n in tcol] + [f"blind_{n}" for n in tcol]
        write_csv(os.path.join(self.out, "prediction.csv"), hdr, rows)
        self.check_setting(self.final)
        self.scr(th)
        jz, _ = self.draws(self.cal["joint"], self.plan.n_pred)
        self.df_prediction([dict(zip(self.names, z[:p])) for z in jz])
        self.joint_ndp = self.surrogate_bands(self.cal["joint"])

    def check_setting(self, ch):
        """The final posterior's mean at the check speeds, at the calibration setting and at
        the validation's (the case file's own: 200 elements, 1 ms, 40 s, window 15-40 s)."""
        if not self.plan.check_speeds:
            return
        mean = dict(zip(self.names, np.mean(ch.samples[:, :len(self.names)], axis=0)))
        us = self.plan.check_speeds
        cal = self.ndp([(U, mean) for U in us])
        full = self.run.line([(E.NDP_CASE, dict(mean, current=U, dt=0.001)) for U in us])
        rows = [[U, n, a[n], b[n], (a[n] - b[n]) / b[n]]
                for U, a, b in zip(us, cal, full) for n in E.NDP_OUT + ["dominant_mode_cf"]]
        write_csv(os.path.join(self.out, "settings_posterior.csv"),
                  ["U", "output", "calibration_setting", "full_setting", "relative"], rows)

    def surrogate_bands(self, ch):
        """The predictive bands of the NDP training speeds from a posterior's samples through
        the surrogates (model, measurement and surrogate error)."""
        p = len(self.names)
        zs = ch.loo_z
        sms = np.exp(zs[:, p:p + len(E.NDP_FIT)])
        out = {}
        for U in self.set.training:
            lms = np.array([self.sur.eval(U, z[:p])[0] for z in zs])
            out[U] = {}
            for n in ("sigma_cf_d", "sigma_il_d"):
                k = E.NDP_OUT.index(n)
                var = sms[:, E.NDP_FIT.index(n)] ** 2 + self.sur.var[U][k] + np.array(
                    [E.eps_log(E.NDP_EPS[n], math.exp(x)) ** 2 for x in lms[:, k]])
                mean, (q1, q2) = L.mixture_quantiles(lms[:, k], var)
                out[U][n] = (mean, q1, q2)
        return out

    def scr(self, th):
        sets = ({"elements": 40, "t_end": 8, "t_stats": 4, "dt": 0.004} if self.quick
                else {"dt": 0.002})
        res = self.run.line([(E.SCR_CASE, dict(sets, **t)) for t in th], profile=True)
        cols = list(res[0][1])
        hdr, data = [], []
        for c in cols:
            a = np.array([prof[c] for _, prof in res])
            if c in ("s_m",):
                hdr.append(c)
                data.append(a[0])
                continue
            hdr += [f"{c}_mean", f"{c}_q025", f"{c}_q975"]
            with warnings.catch_warnings():  # f_cf_hz is nan at the pinned ends in every run
                warnings.simplefilter("ignore", RuntimeWarning)
                data += [np.nanmean(a, axis=0), np.nanquantile(a, 0.025, axis=0),
                         np.nanquantile(a, 0.975, axis=0)]
        rows = [[float(x) for x in r] for r in np.array(data).T]
        write_csv(os.path.join(self.out, "scr_prediction.csv"), hdr, rows)

    def df_prediction(self, th):
        """Every Delta Flume case under the joint posterior's draws (parameter uncertainty)."""
        all_cases = self.df_cases if self.quick else E.read_csv(E.DF_CASES)
        y = np.exp(self.df_log([(c, t) for c in all_cases for t in th]))
        y = y.reshape(len(all_cases), len(th), len(E.DF_OUT))
        rows = []
        for i, c in enumerate(all_cases):
            r = [int(c["case"]), "training" if int(c["case"]) in self.df_meas else "validation"]
            for k, n in enumerate(E.DF_OUT):
                v = y[i, :, k]
                r += [float(np.mean(v)), float(np.quantile(v, 0.025)),
                      float(np.quantile(v, 0.975)),
                      self.df_meas[int(c["case"])][n] if int(c["case"]) in self.df_meas
                      else math.nan]
            rows.append(r)
        hdr = ["case", "role"]
        for n in E.DF_OUT:
            hdr += [f"{n}_mean", f"{n}_q025", f"{n}_q975", f"{n}_measured"]
        write_csv(os.path.join(self.out, "delta_flume_prediction.csv"), hdr, rows)
        self.df_pred = rows


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="synthetic truth, coarse runs")
    ap.add_argument("--out", default="out/line-calibration", help="output directory")
    ap.add_argument("--bin", default="build/bin", help="directory of line, line-mpi, riser")
    ap.add_argument("--np", type=int, default=0, help="MPI ranks for the line host's runs")
    args = ap.parse_args(argv)
    if args.np < 0:
        ap.error("--np must be 0 or more")
    st = Study(args)
    t0 = time.time()
    try:
        st.stage("data", st.data)
        st.stage("settings check and blind prediction", st.settings)
        st.stage("screening", st.screening)
        st.stage("surrogates", st.surrogates)
        st.stage("transfer", st.transfer)
        st.stage("calibration (surrogate DRAM, leave-one-out)", st.calibration)
        st.stage("delayed acceptance", st.delayed_acceptance)
        st.stage("prediction", st.prediction)
    except (RunError, viv.VivError, OSError, ValueError, KeyError) as e:
        print(f"line-calibration: {e}", file=sys.stderr)
        return 1
    report.write(st, time.time() - t0)
    if st.quick:
        return report.check_truth(st, TRUTH)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

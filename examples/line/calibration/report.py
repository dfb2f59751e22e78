"""The demo's plots and index.md, and the quick run's check against its synthetic truth."""

import math
import os

import numpy as np

import experiments as E

PANELS = [("strain_cf_fund_max", "CF strain r.m.s., fundamental, largest"),
          ("sigma_cf_d", "sigma_CF / D"), ("sigma_il_d", "sigma_IL / D"),
          ("f_cf_hz", "f_CF [Hz]")]


def _plt():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        return None


def _measured(st, n):
    us = sorted(st.meas)
    return us, [st.meas[u].get(n, math.nan) for u in us]


def plot_bands(st, plt, path, title, band, extra=None):
    """Four panels against U: band(U, n) -> (mean, q025, q975); the training data."""
    fig, ax = plt.subplots(2, 2, figsize=(11, 8))
    for a, (n, label) in zip(ax.flat, PANELS):
        us = st.set.speeds
        b = np.array([band(u, n) for u in us])
        a.fill_between(us, b[:, 1], b[:, 2], alpha=0.3, label="95 % band")
        a.plot(us, b[:, 0], "-", label="mean")
        if extra:
            extra(a, n)
        mu, mv = _measured(st, n)
        a.plot(mu, mv, "ko", label="training data")
        val = [u for u in us if u not in st.set.training]
        a.plot(val, [a.get_ylim()[0]] * len(val), "r|", ms=12, label="validation speeds")
        a.set_xlabel("U [m/s]")
        a.set_ylabel(label)
    ax.flat[0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plots(st):
    plt = _plt()
    if plt is None:
        return False
    out = st.out
    plot_bands(st, plt, os.path.join(out, "prediction.png"),
               f"NDP: prediction ({st.recommended} calibration, with model and measurement "
               "error)", lambda u, n: st.pred[u, n],
               lambda a, n: a.plot(st.set.speeds, [st.blind[u][n] for u in st.set.speeds],
                                   "k--", lw=0.8, label="blind (seed)"))

    def tr(u, n):
        v = st.transfer_y[u][:, E.NDP_OUT.index(n)]
        return float(np.mean(v)), float(np.quantile(v, 0.025)), float(np.quantile(v, 0.975))

    plot_bands(st, plt, os.path.join(out, "transfer.png"),
               "NDP: the Delta Flume posterior carried over (parameter uncertainty only)", tr)
    # the posterior densities of the three calibrations
    names = st.cal["joint"].names
    cols = 4
    rows = (len(names) + cols - 1) // cols
    fig, ax = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.6 * rows))
    for a, n in zip(ax.flat, names):
        for w, ch in st.cal.items():
            if n in ch.names:
                v = ch.samples[:, ch.names.index(n)]
                a.hist(np.exp(v) if n.startswith("sm_") else v, bins=40, density=True,
                       histtype="step", label=w)
        a.set_title(n, fontsize=9)
    for a in list(ax.flat)[len(names):]:
        a.axis("off")
    ax.flat[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "posterior.png"), dpi=90)
    plt.close(fig)
    # Delta Flume and NDP under the joint calibration
    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    d = st.df_pred
    cs = [r[0] for r in d]
    for a, (k, n) in zip(ax[:2], enumerate(E.DF_OUT)):
        m = np.array([r[2 + 4 * k:6 + 4 * k] for r in d], float)
        a.errorbar(cs, m[:, 0], yerr=[m[:, 0] - m[:, 1], m[:, 2] - m[:, 0]], fmt="o",
                   label="joint, 95 % (parameters)")
        a.plot(cs, m[:, 3], "ks", mfc="none", label="measured (training cases)")
        a.set_xlabel("Delta Flume case")
        a.set_ylabel(n)
    ax[0].legend(fontsize=8)
    j = st.joint_ndp
    us = sorted(j)
    for n, mk in (("sigma_cf_d", "o"), ("sigma_il_d", "s")):
        b = np.array([j[u][n] for u in us])
        ax[2].errorbar(us, b[:, 0], yerr=[b[:, 0] - b[:, 1], b[:, 2] - b[:, 0]], fmt=mk,
                       label=f"{n} joint")
        mu, mv = _measured(st, n)
        ax[2].plot(mu, mv, "k" + mk, mfc="none")
    ax[2].set_xlabel("U [m/s] (NDP training speeds; open: measured)")
    ax[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "joint.png"), dpi=90)
    plt.close(fig)
    return True


def _table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        lines.append("| " + " | ".join(f"{x:.4g}" if isinstance(x, float) else str(x)
                                       for x in r) + " |")
    return "\n".join(lines)


def write(st, total):
    plotted = plots(st)
    ch = st.final
    post = []
    for i, n in enumerate(ch.names):
        s = ch.summary[i]
        f = math.exp if n.startswith("sm_") else (lambda x: x)
        post.append([n, f(s["mean"]), f(s["q025"]), f(s["q975"]), s["ess"], s["rhat"]])
    cov = {}
    for w, U, n, *_, c in st.coverage_rows:
        cov.setdefault((w, n), []).append(c)
    lines = [
        "# One wake for two risers: the line-calibration demo",
        "",
        "Written by `make demo-line-calibration` ("
        + ("--quick, synthetic truth" if st.quick else "full")
        + "); docs/line-calibration.md gives the method and the choices.",
        "",
        "## Stages",
        "",
        _table(["stage", "wall s (this invocation)", "line-host runs", "riser runs",
                "CPU-s of the runs", "runs made now"],
               [[n, round(t), a, b, round(c), m] for n, t, a, b, c, m in st.times]),
        "",
        "Every run is kept in runs/ with its own CPU time, so a stage's cost is its runs' "
        "CPU seconds whether this invocation made them or found them; on 2 idle cores a "
        "stage takes about half its CPU-s of runs, plus the samplers' own time (the wall "
        "time of the stages without runs).",
        "",
        f"Total {total:.0f} s wall on {os.cpu_count()} cores (load "
        f"{' '.join(open('/proc/loadavg').read().split()[:3])} at the end); "
        f"{st.run.retried} runs repeated at half the step.",
        "",
        "## Choices the run made by its fixed rules",
        "",
        f"- Screening: St's largest total index {st.st_max:.3f} "
        f"({'kept' if st.keep_st else 'dropped'}: the rule keeps it at {0.05});"
        f" calibrated: {', '.join(st.names)}.",
        f"- Surrogates: {st.grid_points} points a site (both rules); rules per output: "
        + ", ".join(f"{n} {r}" for n, r in zip(E.NDP_OUT, st.sur.rule)) + "; Delta Flume "
        + ", ".join(f"{n} {r}" for n, r in zip(E.DF_OUT, st.df_sur.rule)) + ".",
        f"- One set or two: {'joint' if st.joint_ok else 'separate'}; recommended: "
        f"{st.recommended}.",
        f"- Delayed acceptance: {st.da.exact_calls} exact evaluations (cap "
        f"{st.plan.da_cap}), "
        + ("the cap bound: the final posterior is the surrogate one" if st.da.stopped
           else "ran to its end")
        + f"; final: {'delayed acceptance' if st.da_final else 'surrogate DRAM'}.",
        "",
        f"## The final posterior ({st.recommended})",
        "",
        _table(["param", "mean", "q025", "q975", "ESS", "R-hat"], post),
        "",
        "## Leave-one-out score, joint against separate",
        "",
        _table(["experiment", "joint", "separate", "difference", "se"],
               [[k, *v] for k, v in st.decision.items()]),
        "",
        "## Coverage of the 95 % bands, each training speed left out",
        "",
        _table(["calibration", "output", "covered", "of"],
               [[w, n, sum(c), len(c)] for (w, n), c in sorted(cov.items())]),
        "",
        "## Files",
        "",
        "settings.csv, transfer.csv, screening.csv, surrogate_check.csv, posterior.csv, "
        "one_or_two.csv, coverage.csv, delayed_acceptance.csv, prediction.csv, "
        "scr_prediction.csv, delta_flume_prediction.csv"
        + (", posterior.png, prediction.png, transfer.png, joint.png" if plotted else
           " (no plots: matplotlib is not installed)") + "; runs/ holds every run.",
        "",
    ]
    path = os.path.join(st.out, "index.md")
    with open(path + ".tmp", "w") as f:  # replaced whole, as every file of the demo
        f.write("\n".join(lines))
    os.replace(path + ".tmp", path)


def check_truth(st, truth):
    """The quick run's numeric truth: every calibrated parameter's 95 % interval holds the
    value the synthetic data came from."""
    bad = 0
    for i, n in enumerate(st.names):
        s = st.final.summary[i]
        ok = s["q025"] <= truth[n] <= s["q975"]
        bad += not ok
        print(f"line-calibration --quick: {n} truth {truth[n]:g}, posterior "
              f"{s['mean']:.4g} [{s['q025']:.4g}, {s['q975']:.4g}]: "
              f"{'ok' if ok else 'MISSED'}")
    return 1 if bad else 0

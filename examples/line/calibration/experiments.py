"""The two experiments, their measurements and how each host runs them.

NDP (Trim et al. 2005): the line host's examples/line/cases/ndp.case at 22 uniform speeds,
measured at the 11 odd ones (examples/line/data/ndp_training.csv, digitised by CableDyn).
Delta Flume (Chaplin et al. 2005): examples/riser at the five training cases of the riser
calibration (examples/riser/data/delta_flume_training.csv).  docs/line-calibration.md gives
every choice.
"""

import csv
import math
import os

import numpy as np

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
NDP_CASE = os.path.join(ROOT, "examples", "line", "cases", "ndp.case")
SCR_CASE = os.path.join(ROOT, "examples", "line", "cases", "scr.case")
NDP_DATA = os.path.join(ROOT, "examples", "line", "data", "ndp_training.csv")
DF_DATA = os.path.join(ROOT, "examples", "riser", "data", "delta_flume_training.csv")
DF_CASES = os.path.join(ROOT, "examples", "riser", "data", "delta_flume_cases.csv")
DF_POSTERIOR = os.path.join(ROOT, "examples", "riser", "data", "delta_flume_posterior.csv")
VALIDATION = os.path.join(ROOT, "docs", "validation", "ndp_uniform.csv")

NDP_D = 0.027
SPEEDS = [round(0.3 + 0.1 * i, 1) for i in range(22)]
TRAINING = [u for u in SPEEDS if round(u * 10) % 2 == 1]

# The line host's outputs (line.md, Output definitions): the fitted five, then the shown one.
NDP_OUT = ["strain_cf_fund_max", "sigma_cf_d", "sigma_il_d", "f_cf_hz", "f_il_hz",
           "strain_cf_total_max"]
NDP_FIT = NDP_OUT[:5]
# The measurement error (the reading error of the published figures), one standard deviation:
# ("abs", e) in the output's unit or ("rel", e) a fraction of the value.
NDP_EPS = {"strain_cf_fund_max": ("rel", 0.03), "sigma_cf_d": ("abs", 0.015),
           "sigma_il_d": ("abs", 0.015), "f_cf_hz": ("abs", 0.3), "f_il_hz": ("abs", 0.3)}
DF_OUT = ["max_cf_d", "max_mean_il_d"]
DF_EPS = {"max_cf_d": ("rel", 0.12), "max_mean_il_d": ("rel", 0.12)}

# The wake parameters: the seed's defaults (docs/model.md) and the boxes.  The calibrated
# five: the Delta Flume calibration's box widened below for CD0 and K (where its posterior
# sat) and St (below the fixed cylinder's 0.19: the box the screening asks for).
SEED = {"St": 0.19, "CL0": 0.3, "CD0": 0.12, "CDfl": 0.2, "Ax": 8.0, "Ay": 18.0,
        "ex": 0.3, "ey": 0.03, "K": 1.0}
CAL_BOX = {"CL0": (0.15, 0.60), "CD0": (0.03, 0.24), "K": (0.25, 2.0), "Ay": (9.0, 36.0),
           "St": (0.12, 0.22)}
SCREEN_BOX = dict(CAL_BOX, CDfl=(0.1, 0.4), Ax=(4.0, 16.0), ex=(0.15, 0.6), ey=(0.015, 0.06))
SCREEN_NAMES = ["St", "CL0", "CD0", "CDfl", "Ax", "Ay", "ex", "ey", "K"]


def eps_log(spec, y):
    """The measurement error on the log scale at the value y."""
    kind, e = spec
    return e if kind == "rel" else e / y


def _value(v):
    if v in ("", None):
        return math.nan
    try:
        return float(v)
    except ValueError:
        return v


def read_csv(path):
    """The rows of a CSV file with '#' comment lines, as dicts of floats (nan for empty,
    a string where the field is not a number)."""
    with open(path, newline="") as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return [{k: _value(v) for k, v in r.items()} for r in csv.DictReader(lines)]


def ndp_data():
    """The training measurements: {U: {output: value}} (nan where not measured)."""
    return {round(r["U"], 1): r for r in read_csv(NDP_DATA)}


def df_data():
    return read_csv(DF_DATA)


class Setting:
    """How the hosts run: the NDP runs' keys (a function of U), the riser's options."""

    def __init__(self, name, ndp, riser, speeds, training, df_cases):
        self.name, self._ndp, self.riser_opts = name, ndp, riser
        self.speeds, self.training, self.df_cases = speeds, training, df_cases

    def ndp_sets(self, U, theta):
        s = dict(self._ndp(U), current=U)
        s.update(theta)
        return s


def _ndp_calibration(U):
    # 25 s with the window 10-25 s (line.md: the 15 s window gives the 40 s one's
    # displacements to 0.2 %), dt 1 ms above 1.0 m/s (43 steps a CF period at 2.4 m/s) and
    # 2 ms up to it (line.md: within 1-2 % of 1 ms at 1.0 m/s).  Checked at every speed
    # against the validation's setting (settings.csv).
    return {"elements": 200, "t_end": 25, "t_stats": 10, "dt": 0.001 if U > 1.05 else 0.002}


def _ndp_quick(U):
    return {"elements": 40, "t_end": 6, "t_stats": 3, "dt": 0.002}


FULL = Setting("full", _ndp_calibration,
               {"elements": 40, "dt": 0.004, "t-end": 30, "window": 15},
               SPEEDS, TRAINING, None)
QUICK = Setting("quick", _ndp_quick,
                {"elements": 20, "dt": 0.005, "t-end": 20, "window": 10},
                [0.3, 0.4, 0.5, 0.6, 0.7], [0.3, 0.5, 0.7], [1, 3])


def ndp_outputs(row, names=NDP_OUT):
    return np.array([row[n] for n in names])


def df_outputs(row):
    return np.array([row[n] for n in DF_OUT])

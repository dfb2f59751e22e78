"""The model-error likelihood, its predictive distribution and the leave-one-out score.

For each fitted output y of a unit (an NDP speed, a Delta Flume case):

    log y = log m(theta) + delta + eps,   delta ~ N(0, sm^2),   eps ~ N(0, se^2)

with sm the output's model error (one per output and experiment, a hyperparameter sampled
with theta, log-uniform prior) and se the measurement's reading error on the log scale
(experiments.eps_log).  A surrogate's own error (its check's mean square) adds to the
variance where the surrogate stands in for the host.  The vector the samplers see is
z = (theta, log sm_1, ..., log sm_J).
"""

import math

import numpy as np

LOG_SM_RANGE = (math.log(0.01), math.log(1.5))  # the prior of each model error sm


class Unit:
    """One unit of data: site (the surrogate's key), log observations (nan: not measured),
    their measurement variances on the log scale, and for each output the index of its model
    error in z after theta (-1: not fitted)."""

    def __init__(self, site, obs, se2, sm_index):
        self.site = site
        self.obs = np.asarray(obs, float)
        self.se2 = np.asarray(se2, float)
        self.sm = np.asarray(sm_index, int)
        self.fit = np.isfinite(self.obs) & (self.sm >= 0)


def unit_loglik(u, lm, sm, extra2=0.0):
    """log p(y_u | model log outputs lm, model errors sm (the vector over J))."""
    k = u.fit
    v = sm[u.sm[k]] ** 2 + u.se2[k] + (extra2[k] if np.ndim(extra2) else extra2)
    r = u.obs[k] - lm[k]
    return float(-0.5 * np.sum(r * r / v + np.log(2 * math.pi * v)))


def split(z, ntheta):
    z = np.asarray(z, float)
    return z[:ntheta], np.exp(z[ntheta:])


def _erf(x):
    """erf on arrays, Abramowitz & Stegun 7.1.26 (absolute error below 1.5e-7: enough for
    a quantile)."""
    t = 1.0 / (1.0 + 0.3275911 * np.abs(x))
    y = 1.0 - t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (
        -1.453152027 + t * 1.061405429)))) * np.exp(-x * x)
    return np.sign(x) * y


def _cdf(x, mu, sd, w):
    return float(np.sum(w * 0.5 * (1 + _erf((x - mu) / (sd * math.sqrt(2))))))


def mixture_quantiles(mu, var, w=None, q=(0.025, 0.975)):
    """Quantiles of y where log y is the mixture of N(mu_s, var_s) with weights w, and the
    mean of y."""
    mu, sd = np.asarray(mu, float), np.sqrt(np.asarray(var, float))
    w = np.full(mu.shape, 1.0 / mu.size) if w is None else np.asarray(w, float) / np.sum(w)
    out = []
    for p in q:
        a, b = float(np.min(mu - 8 * sd)), float(np.max(mu + 8 * sd))
        for _ in range(60):
            c = 0.5 * (a + b)
            if _cdf(c, mu, sd, w) < p:
                a = c
            else:
                b = c
        out.append(math.exp(0.5 * (a + b)))
    mean = float(np.sum(w * np.exp(mu + 0.5 * sd * sd)))
    return mean, out


def loo(ll):
    """Truncated importance-sampling leave-one-out (Ionides 2008) from the per-sample,
    per-unit log-likelihoods ll (S, n): the log predictive density of each unit given the
    others, and the normalised weights (n, S) that turn the full posterior into each
    leave-one-out one."""
    S, n = ll.shape
    elpd, weights = np.empty(n), np.empty((n, S))
    for i in range(n):
        lr = -ll[:, i]
        r = np.exp(lr - lr.max())
        r = np.minimum(r, r.mean() * math.sqrt(S))
        w = r / r.sum()
        m = ll[:, i].max()
        elpd[i] = m + math.log(np.sum(w * np.exp(ll[:, i] - m)))
        weights[i] = w
    return elpd, weights

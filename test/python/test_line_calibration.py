"""The line calibration's numerics (examples/line/calibration/, docs/line-calibration.md)
against closed forms: the predictive mixture's quantiles, the leave-one-out score of a
conjugate normal model, the model-error likelihood, and the surrogates' rule choice."""

import math
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "examples", "line", "calibration"))

import likelihood as L  # noqa: E402
import surrogate as S  # noqa: E402

Z975 = 1.959963984540054


def test_one_component_is_the_lognormal():
    mean, (q1, q2) = L.mixture_quantiles([0.3], [0.04])
    assert q1 == pytest.approx(math.exp(0.3 - Z975 * 0.2), rel=1e-6)
    assert q2 == pytest.approx(math.exp(0.3 + Z975 * 0.2), rel=1e-6)
    assert mean == pytest.approx(math.exp(0.3 + 0.02), rel=1e-12)


def test_mixture_quantile_solves_its_distribution_function():
    mu, var, w = np.array([-1.0, 0.5]), np.array([0.09, 0.25]), np.array([0.3, 0.7])
    _, (q1, q2) = L.mixture_quantiles(mu, var, w)
    for q, p in ((q1, 0.025), (q2, 0.975)):
        F = sum(wi * 0.5 * (1 + math.erf((math.log(q) - m) / math.sqrt(2 * v)))
                for m, v, wi in zip(mu, var, w))
        assert F == pytest.approx(p, abs=1e-6)


def test_loo_of_a_normal_mean_against_the_exact_one():
    # y_i ~ N(theta, 1), flat prior: theta | y ~ N(ybar, 1/n) sampled exactly; leaving y_i
    # out, y_i ~ N(ybar_-i, 1 + 1/(n-1)).  Importance sampling with 40000 draws: 0.01.
    rng = np.random.default_rng(5)
    y = rng.normal(0.4, 1.0, 12)
    n = y.size
    theta = rng.normal(y.mean(), 1 / math.sqrt(n), 40000)
    ll = -0.5 * (y[None, :] - theta[:, None]) ** 2 - 0.5 * math.log(2 * math.pi)
    elpd, w = L.loo(ll)
    for i in range(n):
        m = (y.sum() - y[i]) / (n - 1)
        v = 1 + 1 / (n - 1)
        exact = -0.5 * (y[i] - m) ** 2 / v - 0.5 * math.log(2 * math.pi * v)
        assert elpd[i] == pytest.approx(exact, abs=0.01)
        assert w[i].sum() == pytest.approx(1.0)


def test_unit_loglik_is_the_gaussian_of_the_fitted_outputs():
    u = L.Unit("s", [math.log(2.0), math.nan, math.log(5.0)], [0.01, 0.0, 0.04], [0, 1, -1])
    lm = np.array([math.log(1.8), 0.0, 0.0])
    sm = np.array([0.1, 0.2])
    v = 0.1 ** 2 + 0.01 + 0.0025
    want = -0.5 * ((math.log(2.0) - math.log(1.8)) ** 2 / v + math.log(2 * math.pi * v))
    assert L.unit_loglik(u, lm, sm, np.array([0.0025, 0.0, 0.0])) == pytest.approx(want)


def test_each_output_takes_the_rule_that_represents_it():
    # f0 is a quadratic (level-2 Clenshaw-Curtis holds it exactly), f1 is piecewise linear
    # with its kink on a node (the local rule holds it exactly).
    def f(p):
        x, y = p
        return np.array([1 + x * x + 0.5 * x * y, 2 + abs(y) + 0.3 * x])

    s = S.Surrogates(["a"], ["x", "y"], [-1, -1], [1, 1], 2, 2)
    vals = {("a", S._key(p)): f(p) for p in s.points()}
    s.load(vals)
    assert s.rule == ["clenshaw-curtis", "local-linear"]
    assert s.var["a"][0] < 1e-20 and s.var["a"][1] < 1e-20
    t = np.array([[0.3, -0.7]])
    assert s.eval("a", t)[0] == pytest.approx(f(t[0]), abs=1e-12)

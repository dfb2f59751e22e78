"""Per-site surrogates of the log outputs, on two rules at once, each checking the other.

A site is one NDP speed or one Delta Flume case.  Its two grids, Clenshaw-Curtis (a global
polynomial) and the local piecewise-linear rule, at the same level, share all points but
the ten at +-1/sqrt(2) (CC) and +-1/2 (local) of each axis: both cost one union of runs, and
each rule's own points are an out-of-sample check of the other.  Each output takes the rule
whose check error is the smaller over all sites (f_cf, a staircase in St, takes the local
rule where the polynomial rings); that rule's mean squared check error at a site is added
to the likelihood's variance there.
"""

import numpy as np

import viv

RULES = ("clenshaw-curtis", "local-linear")


def _key(p):
    return tuple(np.round(p, 12))


class Surrogates:
    """Surrogates of nout log outputs at each of `sites` over the box (names, lo, hi)."""

    def __init__(self, sites, names, lo, hi, nout, level):
        self.sites, self.names = list(sites), list(names)
        self.lo, self.hi = np.asarray(lo, float), np.asarray(hi, float)
        self.nout, self.level = nout, level
        self.grid = {}
        for s in self.sites:
            for r in RULES:
                g = viv.Sgc(len(self.names), nout)
                for i in range(len(self.names)):
                    g.set_input_range(i, self.lo[i], self.hi[i])
                g.isotropic(level, rule=r)
                self.grid[s, r] = g

    def points(self):
        """The distinct parameter points every grid needs (the same at every site)."""
        seen = {}
        for r in RULES:
            for p in self.grid[self.sites[0], r].needed_points()[1]:
                seen.setdefault(_key(p), p)
        return list(seen.values())

    def load(self, values):
        """values: {(site, point key): log outputs (nout,)} at every needed point."""
        for (s, r), g in self.grid.items():
            _, p = g.needed_points()
            g.load_values(np.array([values[s, _key(q)] for q in p]))
        self._check(values)

    def _check(self, values):
        """Each rule at the other's own points: r.m.s. log errors (rule, site, output)."""
        own = {r: {_key(q) for q in self.grid[self.sites[0], r].points()[1]} for r in RULES}
        self.check = {}
        self.check_points = {}
        for a, b in ((0, 1), (1, 0)):
            ra, rb = RULES[a], RULES[b]
            pts = [q for q in self.grid[self.sites[0], rb].points()[1] if _key(q) not in own[ra]]
            self.check_points[ra] = pts
            for s in self.sites:
                exact = np.array([values[s, _key(q)] for q in pts])
                pred = self.grid[s, ra].eval(self.xi(np.array(pts)))
                self.check[ra, s] = pred - exact
        rms = {r: np.sqrt(np.mean([self.check[r, s] ** 2 for s in self.sites], axis=(0, 1)))
               for r in RULES}
        self.rms = rms
        self.rule = [RULES[int(rms[RULES[1]][k] < rms[RULES[0]][k])] for k in range(self.nout)]
        self.var = {s: np.array([np.mean(self.check[self.rule[k], s][:, k] ** 2)
                                 for k in range(self.nout)]) for s in self.sites}

    def xi(self, theta):
        return np.clip(2 * (np.atleast_2d(theta) - self.lo) / (self.hi - self.lo) - 1, -1, 1)

    def eval(self, site, theta):
        """The log outputs at theta (n, dim) -> (n, nout), each from its chosen rule."""
        x = self.xi(theta)
        out = {r: self.grid[site, r].eval(x) for r in set(self.rule)}
        return np.column_stack([out[self.rule[k]][:, k] for k in range(self.nout)])


def screen(sites, names, lo, hi, nout, run, budget, tol=1e-2, max_level=4):
    """Total and first-order Sobol indices of nout log outputs at each site by
    dimension-adaptive Clenshaw-Curtis collocation (at most `budget` runs a site).
    run(site, params (n, dim)) -> log outputs (n, nout).  Returns {site: (s1, st, runs)}."""
    out = {}
    for s in sites:
        g = viv.Sgc(len(names), nout)
        for i in range(len(names)):
            g.set_input_range(i, lo[i], hi[i])
        g.set_budget(budget)
        g.adapt_dimension(tol, max_level)
        while g.needed:
            _, p = g.needed_points()
            g.load_values(run(s, p))
        s1, st = g.sobol()
        out[s] = (s1, st, g.npoints)
    return out

"""The samplers: DRAM on a surrogate likelihood, delayed acceptance against exact runs with a
cap on the exact evaluations, and the summaries of their chains (libviv's viv_mcmc through
the Python binding)."""

import viv


class Chains:
    """A finished run: samples (after burn-in, chains pooled), per-parameter summaries,
    the sampler's counts."""

    def __init__(self, m, names, burn, stopped=False):
        theta, lp = m.samples_array()
        self.names = list(names)
        self.iterations = theta.shape[1]
        self.burn = min(burn, self.iterations // 2)
        self.samples = theta[:, self.burn:, :].reshape(-1, theta.shape[2])
        self.chain_means = theta[:, self.burn:, :].mean(axis=1)  # (chains, dim)
        try:
            self.summary = [m.summary(self.burn, i) for i in range(len(names))]
        except viv.VivError:  # a run the cap stopped within its first iterations
            self.summary = None
        self.counts = [m.counts(k) for k in range(m.chains)]
        self.stopped = stopped
        try:
            self.screen = [m.screen_counts(k) for k in range(m.chains)]
        except viv.VivError:
            self.screen = None

    def rhat_max(self):
        return max(s["rhat"] for s in self.summary) if self.summary else float("inf")


def _sampler(names, lo, hi, chains, iters, seed, starts, cov):
    m = viv.Mcmc(len(names), names)
    for i in range(len(names)):
        m.prior_uniform(i, lo[i], hi[i])
    m.chains = chains
    m.samples = iters
    m.set_seed(seed)
    for c in range(chains):
        m.set_start(c, starts[c])
    m.set_proposal_cov(cov)
    m.set_adaptation(min(200, iters // 4), 50)
    return m


def dram(loglik, names, lo, hi, chains, iters, seed, starts, cov):
    """DRAM on loglik(z) (uniform priors on the box lo, hi)."""
    m = _sampler(names, lo, hi, chains, iters, seed, starts, cov)
    m.set_loglik(loglik)
    m.run()
    return Chains(m, names, iters // 2)


def delayed(exact, screen, names, lo, hi, chains, iters, seed, starts, cov, cap):
    """Delayed acceptance: the surrogate screens, the exact loglik decides.  The run stops
    after the iteration in which the exact evaluations reach `cap` (Chains.stopped)."""
    calls = [0]

    def counted(z):
        calls[0] += 1
        return exact(z)

    m = _sampler(names, lo, hi, chains, iters, seed, starts, cov)
    m.set_loglik(counted)
    m.set_screening(screen)
    m.set_block(1)
    m.set_progress(lambda done, total: 1 if calls[0] >= cap else 0)
    rc = m.run()
    ch = Chains(m, names, iters // 2, stopped=(rc == viv.STOPPED))
    ch.exact_calls = calls[0]
    return ch

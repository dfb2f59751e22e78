/* One iteration of a chain: random-walk Metropolis with a Gaussian
 * proposal, optionally followed by a second, shrunk, delayed-rejection
 * stage (Tierney & Mira 1999; Mira 2001), and the adaptive-Metropolis
 * update of the proposal covariance (Haario, Saksman & Tamminen 2001);
 * both together are DRAM (Haario, Laine, Mira & Saksman 2006).
 *
 * Delayed acceptance (Christen & Fox 2005): with a screening
 * log-posterior pi*, the whole (DR) kernel K* above runs on pi* instead of
 * pi; K* is reversible with respect to pi*, so a move x -> y it makes is
 * then accepted with min(1, pi(y) pi*(x) / (pi(x) pi*(y))), which makes
 * the composite kernel reversible with respect to the exact pi:
 * pi(x) K*(x,y) a(x,y) = K*(x,y) pi*(x) min(pi(x)/pi*(x), pi(y)/pi*(y)),
 * symmetric in x, y.  Every iteration K* leaves at x costs no exact run. */
#include <string.h>

#include <gsl/gsl_randist.h>

#include "mcmc_impl.h"

int vivp_mcmc_adaptive(const viv_mcmc *m)
{
    return m->sampler == VIV_MCMC_AM || m->sampler == VIV_MCMC_DRAM;
}

static int delayed_rejection(const viv_mcmc *m)
{
    return m->sampler == VIV_MCMC_DR || m->sampler == VIV_MCMC_DRAM;
}

/* min(1, exp(x)) with exp(-Inf) = 0 and NaN treated as -Inf. */
static double min1exp(double x) { return x >= 0 ? 1.0 : (x > -INFINITY ? exp(x) : 0.0); }

double viv_mcmc_dr_alpha2(double lp_x, double lp_y1, double lp_y2, double lq1_x_y1, double lq1_y1_x,
                          double lq1_y2_y1, double lq1_y1_y2, double lq2_fwd, double lq2_rev)
{
    if (!(lp_y2 > -INFINITY))
        return 0.0;
    /* First-stage acceptance probabilities a1(x, y1) and a1(y2, y1); a
     * rejected y1 outside the support (lp_y1 = -Inf) gives 0 for both. */
    double a_x = lp_y1 > -INFINITY ? min1exp(lp_y1 + lq1_y1_x - lp_x - lq1_x_y1) : 0.0;
    double a_y2 = lp_y1 > -INFINITY ? min1exp(lp_y1 + lq1_y1_y2 - lp_y2 - lq1_y2_y1) : 0.0;
    if (a_y2 >= 1.0)
        return 0.0; /* the reverse path would have stopped at y1 */
    if (a_x >= 1.0)
        return 1.0; /* not reached from x: any value keeps the balance */
    /* In linear space: three exp calls, no log (this is the sampler's inner loop). */
    double r = exp(lp_y2 + lq1_y2_y1 + lq2_rev - lp_x - lq1_x_y1 - lq2_fwd) * (1.0 - a_y2) /
               (1.0 - a_x);
    return r < 1.0 ? r : 1.0;
}

double viv_mcmc_da_alpha(double lp_x, double lp_y, double lpa_x, double lpa_y)
{
    return lp_y > -INFINITY ? min1exp((lp_y - lp_x) - (lpa_y - lpa_x)) : 0.0;
}

/* -|L^-1 v|^2 / 2: the log of the Gaussian proposal density of a step v,
 * up to the constant that cancels in every ratio. */
static double log_q(const double *L, int d, const double *v, double *w)
{
    double s = 0;
    for (int i = 0; i < d; i++) {
        double r = v[i];
        for (int k = 0; k < i; k++)
            r -= L[i * d + k] * w[k];
        w[i] = r / L[i * d + i];
        s += w[i] * w[i];
    }
    return -0.5 * s;
}

/* d is small: a loop beats a call to memcpy. */
static void copy(double *dst, const double *src, int d)
{
    for (int i = 0; i < d; i++)
        dst[i] = src[i];
}

static void draw_normals(gsl_rng *rng, int d, double *z)
{
    for (int i = 0; i < d; i++)
        z[i] = gsl_ran_gaussian_ziggurat(rng, 1.0);
}

/* The second stage from x after y1 (value lp1) was rejected: y2 = x +
 * scale L z.  Both proposals are symmetric, so q2's ratio is 1, and
 * q1(x, y1) is exp(-|z1|^2 / 2). */
static int second_stage(const viv_mcmc *m, viv_chain *c, int chain, viv_logpost_fn eval,
                        double lp_x, double lp1, double lq_x_y1, double *lp2)
{
    int d = m->d;
    double *y1 = c->work, *y2 = c->work + d, *z = c->work + 2 * d, *w = c->work + 3 * d;
    draw_normals(c->rng, d, z);
    vivp_chol_apply(c->chol, d, m->dr_scale, c->x, z, y2);
    c->s.counts[VIV_MCMC_PROPOSED2]++;
    eval(m, c, chain, y2, lp2);
    if (!(*lp2 > -INFINITY))
        return 0;
    for (int i = 0; i < d; i++)
        z[i] = y1[i] - y2[i];
    double lq_y2_y1 = log_q(c->chol, d, z, w);
    double a2 =
        viv_mcmc_dr_alpha2(lp_x, lp1, *lp2, lq_x_y1, lq_x_y1, lq_y2_y1, lq_y2_y1, 0.0, 0.0);
    return a2 >= 1.0 || gsl_rng_uniform(c->rng) < a2;
}

/* Welford's update of the running mean and the sums of squared deviations. */
static void update_moments(viv_chain *c, int d)
{
    double n = (double)++c->s.nadapt;
    double *dx = c->work + 3 * d;
    for (int i = 0; i < d; i++) {
        dx[i] = c->x[i] - c->mean[i];
        c->mean[i] += dx[i] / n;
    }
    for (int i = 0; i < d; i++)
        for (int j = 0; j <= i; j++)
            c->cov[i * d + j] += dx[i] * (c->x[j] - c->mean[j]);
}

/* Diagonal of the initial proposal covariance, the scale of the regularisation. */
static double cov0_diag(const viv_mcmc *m, int i)
{
    double w = vivp_prior_width(&m->prior[i]) / 10;
    return m->cov0 ? m->cov0[i * m->d + i] : w * w;
}

/* Haario 2001: C = 2.38^2/d (Cov(x_0 .. x_it) + eps diag(C_0)); a factor
 * that fails even with jitter keeps the previous proposal. */
static void adapt(const viv_mcmc *m, viv_chain *c, long it)
{
    int d = m->d;
    if (!vivp_mcmc_adaptive(m))
        return;
    update_moments(c, d);
    if (it < m->adapt_start || (it - m->adapt_start) % m->adapt_interval != 0 || c->s.nadapt < 2)
        return;
    double sd = 2.38 * 2.38 / d, inv = 1.0 / (double)(c->s.nadapt - 1);
    double *a = c->work + 4 * d + m->gauss.n, *scratch = a + d * d;
    for (int i = 0; i < d; i++)
        for (int j = 0; j <= i; j++) {
            double v = c->cov[i * d + j] * inv + (i == j ? m->adapt_eps * cov0_diag(m, i) : 0);
            a[i * d + j] = a[j * d + i] = sd * v;
        }
    vivp_cholesky_reg(a, d, c->chol, scratch);
}

/* The default initial proposal covariance diag((width/10)^2), or the user's. */
void vivp_mcmc_cov0(const viv_mcmc *m, double *cov)
{
    int d = m->d;
    if (m->cov0) {
        memcpy(cov, m->cov0, sizeof *cov * d * d);
        return;
    }
    memset(cov, 0, sizeof *cov * d * d);
    for (int i = 0; i < d; i++)
        cov[i * d + i] = cov0_diag(m, i);
}

/* The (DR) kernel on the log-posterior `eval`, whose value at x is
 * `lp_x`: the stage (1 or 2) whose candidate (work y1 or y2) it accepted,
 * with its value in *lp, or 0 when it stays at x. */
static int kernel(const viv_mcmc *m, viv_chain *c, int chain, viv_logpost_fn eval, double lp_x,
                  double *lp)
{
    int d = m->d;
    double *y1 = c->work, *z = c->work + 2 * d;
    draw_normals(c->rng, d, z);
    vivp_chol_apply(c->chol, d, 1.0, c->x, z, y1);
    c->s.counts[VIV_MCMC_PROPOSED]++;
    eval(m, c, chain, y1, lp);
    double la = *lp - lp_x;
    if (*lp > -INFINITY && (la >= 0 || gsl_rng_uniform(c->rng) < exp(la)))
        return 1;
    if (!delayed_rejection(m))
        return 0;
    double lq_x_y1 = 0, lp1 = *lp;
    for (int i = 0; i < d; i++)
        lq_x_y1 -= 0.5 * z[i] * z[i];
    return second_stage(m, c, chain, eval, lp_x, lp1, lq_x_y1, lp) ? 2 : 0;
}

/* Delayed acceptance's exact stage for the candidate y that passed the
 * screen with screening value lpa: its exact value into *lp, and whether
 * it is accepted. */
static int exact_stage(const viv_mcmc *m, viv_chain *c, int chain, const double *y, double lpa,
                       double *lp)
{
    c->s.screen[VIV_MCMC_SCREEN_PASSED]++;
    vivp_mcmc_logpost(m, c, chain, y, lp);
    double a = viv_mcmc_da_alpha(c->s.logpost, *lp, c->s.logpost_approx, lpa);
    return a >= 1.0 || gsl_rng_uniform(c->rng) < a;
}

void vivp_mcmc_step(const viv_mcmc *m, viv_chain *c, int chain, long it)
{
    int d = m->d, screen = m->screen != NULL;
    double lp = -INFINITY, lpa = -INFINITY;
    int stage = screen ? kernel(m, c, chain, vivp_mcmc_logpost_approx, c->s.logpost_approx, &lpa)
                       : kernel(m, c, chain, vivp_mcmc_logpost, c->s.logpost, &lp);
    const double *y = stage == 2 ? c->work + d : c->work;
    if (screen && stage == 0)
        c->s.screen[VIV_MCMC_SCREENED_OUT]++;
    if (screen && stage != 0 && !exact_stage(m, c, chain, y, lpa, &lp))
        stage = 0;
    if (stage != 0) {
        c->s.counts[stage == 1 ? VIV_MCMC_ACCEPTED1 : VIV_MCMC_ACCEPTED2]++;
        copy(c->x, y, d);
        c->s.logpost = lp;
        c->s.logpost_approx = lpa;
    }
    double *row = c->samples + (size_t)it * (d + 1);
    row[0] = c->s.logpost;
    copy(row + 1, c->x, d);
    adapt(m, c, it);
}

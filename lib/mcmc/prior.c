/* Priors: uniform, normal, log-normal.  A point outside the support has
 * log-density -Inf, and the sampler rejects it before running the target. */
#include <gsl/gsl_randist.h>

#include "mcmc_impl.h"

#define LOG_SQRT_2PI 0.91893853320467274178

double vivp_prior_logpdf(const viv_prior *p, double x)
{
    switch (p->kind) {
    case PRIOR_UNIFORM:
        return (x >= p->a && x <= p->b) ? p->c : -INFINITY;
    case PRIOR_NORMAL: {
        double z = (x - p->a) / p->b;
        return p->c - 0.5 * z * z;
    }
    case PRIOR_LOGNORMAL: {
        if (!(x > 0))
            return -INFINITY;
        double lx = log(x), z = (lx - p->a) / p->b;
        return p->c - 0.5 * z * z - lx;
    }
    default:
        return -INFINITY;
    }
}

viv_prior vivp_prior_make(int kind, double a, double b)
{
    viv_prior p = {kind, a, b, kind == PRIOR_UNIFORM ? -log(b - a) : -log(b) - LOG_SQRT_2PI};
    return p;
}

double vivp_prior_draw(const viv_prior *p, gsl_rng *rng)
{
    switch (p->kind) {
    case PRIOR_UNIFORM:
        return p->a + (p->b - p->a) * gsl_rng_uniform(rng);
    case PRIOR_NORMAL:
        return p->a + p->b * gsl_ran_gaussian_ziggurat(rng, 1.0);
    default:
        return exp(p->a + p->b * gsl_ran_gaussian_ziggurat(rng, 1.0));
    }
}

/* A typical width of the prior, for the default proposal. */
double vivp_prior_width(const viv_prior *p)
{
    switch (p->kind) {
    case PRIOR_UNIFORM:
        return p->b - p->a;
    case PRIOR_NORMAL:
        return 4 * p->b;
    default:
        return 4 * p->b * exp(p->a);
    }
}

int vivp_prior_check(const viv_mcmc *m, const double *theta)
{
    for (int i = 0; i < m->d; i++)
        if (!vivp_finite(vivp_prior_logpdf(&m->prior[i], theta[i])))
            return i;
    return -1;
}

int viv_mcmc_prior_logpdf(const viv_mcmc *m, const double *theta, double *logp)
{
    if (!m || !theta || !logp)
        return vivp_fail_null(NULL, __func__, !m ? "m" : !theta ? "theta" : "logp");
    double s = 0;
    for (int i = 0; i < m->d; i++) {
        if (m->prior[i].kind == PRIOR_NONE)
            return vivp_fail(NULL, VIV_EINVAL, "no prior for %s", m->names[i]);
        if (!vivp_finite(theta[i]))
            return vivp_fail(NULL, VIV_EINVAL, "%s = %g is not finite", m->names[i], theta[i]);
        s += vivp_prior_logpdf(&m->prior[i], theta[i]);
    }
    *logp = s;
    return VIV_OK;
}

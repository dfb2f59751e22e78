/* Posterior summaries after burn-in: statistics per parameter (pooled or
 * per chain), correlation matrix, kernel density estimate, running means. */
#include <stdlib.h>
#include <string.h>

#include "mcmc_impl.h"

static const char *const stat_names[VIV_MCMC_NSTATS] = {"mean", "sd",  "q025", "q500", "q975",
                                                        "iact", "ess", "mcse", "rhat", "geweke"};

const char *viv_mcmc_stat_name(int stat)
{
    return (stat >= 0 && stat < VIV_MCMC_NSTATS) ? stat_names[stat] : NULL;
}

/* Shared argument checks of the result functions; writes the message. */
static int check_results(const viv_mcmc *m, long burn, int param, long min_after)
{
    char *err = NULL; /* const handle: viv_last_errmsg() only */
    int rc = vivp_chains_require_held(m);
    if (rc != 0)
        return rc;
    if (param < 0 || param >= m->d)
        return vivp_fail(err, VIV_EINVAL, "parameter %d outside 0..%d", param, m->d - 1);
    if (burn < 0 || m->done - burn < min_after)
        return vivp_fail(err, VIV_EINVAL, "burn-in %ld leaves fewer than %ld of %ld iterations",
                        burn, min_after, m->done);
    return VIV_OK;
}

/* A chain index in lo..chains-1 (lo = -1 allows "all chains"). */
static int check_chain(const viv_mcmc *m, int chain, int lo)
{
    if (chain < lo || chain >= m->nchains)
        return vivp_fail(NULL, VIV_EINVAL, "chain %d outside %d..%d", chain, lo,
                        m->nchains - 1);
    return VIV_OK;
}

/* Column `param` of chain k after burn: values col[i * stride]. */
static const double *column(const viv_mcmc *m, int k, long burn, int param)
{
    return m->chains[k].samples + (size_t)burn * (m->d + 1) + 1 + param;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Quantile p of sorted values (linear interpolation, Hyndman & Fan type 7). */
static double quantile_sorted(const double *v, size_t n, double p)
{
    double h = (double)(n - 1) * p;
    size_t i = (size_t)h;
    return i + 1 < n ? v[i] + (h - (double)i) * (v[i + 1] - v[i]) : v[n - 1];
}

/* The pooled values of chains [k0, k1) sorted, and their mean and sd. */
static int pooled(const viv_mcmc *m, int k0, int k1, long burn, int param, double **out,
                  size_t *nout, double *mean, double *sd)
{
    size_t n = (size_t)(m->done - burn), stride = (size_t)m->d + 1, total = n * (k1 - k0);
    double *v = vivp_malloc(sizeof *v * total);
    if (!v)
        return vivp_fail(NULL, VIV_ENOMEM, "out of memory for %zu samples", total);
    double s = 0, ss = 0;
    for (int k = k0; k < k1; k++) {
        const double *x = column(m, k, burn, param);
        for (size_t i = 0; i < n; i++)
            s += v[(k - k0) * n + i] = x[i * stride];
    }
    *mean = s / (double)total;
    for (size_t i = 0; i < total; i++)
        ss += (v[i] - *mean) * (v[i] - *mean);
    *sd = sqrt(ss / (double)(total - 1));
    qsort(v, total, sizeof *v, cmp_double);
    *out = v;
    *nout = total;
    return VIV_OK;
}

int viv_mcmc_summary(const viv_mcmc *m, long burn, int chain, int param,
                     double out[VIV_MCMC_NSTATS])
{
    if (!m || !out)
        return vivp_fail_null(NULL, __func__, m ? "out" : "m");
    int rc = check_results(m, burn, param, 4);
    if (rc != 0)
        return rc;
    if ((rc = check_chain(m, chain, -1)) != 0)
        return rc;
    int k0 = chain < 0 ? 0 : chain, k1 = chain < 0 ? m->nchains : chain + 1;
    size_t n = (size_t)(m->done - burn), stride = (size_t)m->d + 1, total;
    const double **cols = vivp_malloc(sizeof *cols * (k1 - k0));
    double *v = NULL, mean, sd;
    rc = cols ? pooled(m, k0, k1, burn, param, &v, &total, &mean, &sd)
              : vivp_fail(NULL, VIV_ENOMEM, "%s: out of memory", __func__);
    if (rc != 0) {
        free(cols);
        return rc;
    }
    double r[VIV_MCMC_NSTATS] = {mean, sd, quantile_sorted(v, total, 0.025),
                                 quantile_sorted(v, total, 0.5), quantile_sorted(v, total, 0.975)};
    double tau_sum = 0, ess = 0, gz = 0;
    for (int k = k0; k < k1; k++) {
        cols[k - k0] = column(m, k, burn, param);
        double tau = vivp_diag_iact(cols[k - k0], n, stride);
        double z = vivp_diag_geweke(cols[k - k0], n, stride);
        tau_sum += tau;
        ess += (double)n / tau;
        if (fabs(z) > fabs(gz))
            gz = z;
    }
    r[VIV_MCMC_IACT] = tau_sum / (k1 - k0);
    r[VIV_MCMC_ESS] = ess;
    r[VIV_MCMC_MCSE] = sd / sqrt(ess);
    r[VIV_MCMC_RHAT] = vivp_diag_split_rhat(cols, k1 - k0, n, stride);
    r[VIV_MCMC_GEWEKE] = gz;
    memcpy(out, r, sizeof r);
    free(cols);
    free(v);
    return VIV_OK;
}

int viv_mcmc_correlation(const viv_mcmc *m, long burn, double *corr)
{
    if (!m || !corr)
        return vivp_fail_null(NULL, __func__, m ? "corr" : "m");
    int rc = check_results(m, burn, 0, 2), d = m->d;
    if (rc != 0)
        return rc;
    double *mean = vivp_calloc((size_t)d, sizeof *mean), *c = vivp_calloc((size_t)d * d, sizeof *c);
    if (!mean || !c) {
        free(mean);
        free(c);
        return vivp_fail(NULL, VIV_ENOMEM, "%s: out of memory", __func__);
    }
    size_t n = (size_t)(m->done - burn), stride = (size_t)d + 1;
    for (int k = 0; k < m->nchains; k++)
        for (int i = 0; i < d; i++) {
            const double *x = column(m, k, burn, i);
            for (size_t t = 0; t < n; t++)
                mean[i] += x[t * stride] / (double)(n * m->nchains);
        }
    for (int k = 0; k < m->nchains; k++)
        for (size_t t = 0; t < n; t++) {
            const double *row = column(m, k, burn, 0) + t * stride;
            for (int i = 0; i < d; i++)
                for (int j = 0; j <= i; j++)
                    c[i * d + j] += (row[i] - mean[i]) * (row[j] - mean[j]);
        }
    for (int i = 0; i < d; i++)
        for (int j = 0; j <= i; j++) {
            double den = sqrt(c[i * d + i] * c[j * d + j]);
            corr[i * d + j] = corr[j * d + i] = i == j ? 1.0 : (den > 0 ? c[i * d + j] / den : 0);
        }
    free(mean);
    free(c);
    return VIV_OK;
}

int viv_mcmc_kde(const viv_mcmc *m, long burn, int param, const double *x, size_t n,
                 double *density)
{
    if (!m || (!x && n) || (!density && n))
        return vivp_fail_null(NULL, __func__, !m ? "m" : !x ? "x" : "density");
    int rc = check_results(m, burn, param, 4);
    if (rc != 0)
        return rc;
    if (!vivp_all_finite(x, n))
        return vivp_fail(NULL, VIV_EINVAL, "KDE points must be finite");
    double *v, mean, sd;
    size_t total;
    if ((rc = pooled(m, 0, m->nchains, burn, param, &v, &total, &mean, &sd)) != 0)
        return rc;
    double iqr = quantile_sorted(v, total, 0.75) - quantile_sorted(v, total, 0.25);
    double spread = iqr > 0 && iqr / 1.34 < sd ? iqr / 1.34 : sd;
    double h = 0.9 * spread * pow((double)total, -0.2);
    if (!(h > 0))
        h = 1e-12 * (fabs(mean) + 1); /* every sample equal: a spike */
    double norm = 1.0 / ((double)total * h * sqrt(2 * VIV_PI));
    for (size_t j = 0; j < n; j++) {
        double s = 0;
        for (size_t i = 0; i < total; i++) {
            double u = (x[j] - v[i]) / h;
            if (u * u < 80) /* exp(-40) is below the rounding of the sum */
                s += exp(-0.5 * u * u);
        }
        density[j] = s * norm;
    }
    free(v);
    return VIV_OK;
}

int viv_mcmc_running_mean(const viv_mcmc *m, int chain, int param, double *out)
{
    if (!m || !out)
        return vivp_fail_null(NULL, __func__, m ? "out" : "m");
    int rc = check_results(m, 0, param, 1);
    if (rc != 0)
        return rc;
    if ((rc = check_chain(m, chain, 0)) != 0)
        return rc;
    const double *x = column(m, chain, 0, param);
    size_t stride = (size_t)m->d + 1;
    double s = 0;
    for (long k = 0; k < m->done; k++) {
        s += x[(size_t)k * stride];
        out[k] = s / (double)(k + 1);
    }
    return VIV_OK;
}

int viv_mcmc_get_chain(const viv_mcmc *m, int chain, double *theta, double *logpost)
{
    if (!m || !theta)
        return vivp_fail_null(NULL, __func__, m ? "theta" : "m");
    int rc = check_results(m, 0, 0, 1);
    if (rc != 0)
        return rc;
    if ((rc = check_chain(m, chain, 0)) != 0)
        return rc;
    const double *row = m->chains[chain].samples;
    for (long k = 0; k < m->done; k++, row += m->d + 1) {
        memcpy(theta + (size_t)k * m->d, row + 1, sizeof *theta * m->d);
        if (logpost)
            logpost[k] = row[0];
    }
    return VIV_OK;
}

/* The counters of a chain after a run: `screen` picks the delayed-acceptance ones. */
static int chain_counters(const viv_mcmc *m, int chain, int screen, long *counts)
{
    int rc = check_results(m, 0, 0, 1);
    if (rc == 0)
        rc = check_chain(m, chain, 0);
    if (rc != 0)
        return rc;
    const viv_chain_scalars *s = &m->chains[chain].s;
    if (screen)
        memcpy(counts, s->screen, sizeof s->screen);
    else
        memcpy(counts, s->counts, sizeof s->counts);
    return VIV_OK;
}

int viv_mcmc_get_counts(const viv_mcmc *m, int chain, long counts[VIV_MCMC_NCOUNTS])
{
    if (!m || !counts)
        return vivp_fail_null(NULL, __func__, m ? "counts" : "m");
    return chain_counters(m, chain, 0, counts);
}

int viv_mcmc_get_screen_counts(const viv_mcmc *m, int chain, long counts[VIV_MCMC_NSCREEN])
{
    if (!m || !counts)
        return vivp_fail_null(NULL, __func__, m ? "counts" : "m");
    return chain_counters(m, chain, 1, counts);
}

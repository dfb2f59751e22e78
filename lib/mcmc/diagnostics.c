/* Convergence diagnostics on one column of samples (values x[i * stride]):
 * integrated autocorrelation time by Sokal's adaptive window, split-R-hat
 * (Gelman et al., Bayesian Data Analysis, 3rd ed., 11.4) and Geweke's z. */
#include "mcmc_impl.h"

/* Sokal's window constant: the smallest M with M >= C tau(M). */
#define SOKAL_C 5.0

static double column_mean(const double *x, size_t n, size_t stride)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += x[i * stride];
    return s / (double)n;
}

/* Unnormalised autocovariance at lag t. */
static double autocov(const double *x, size_t n, size_t stride, double mean, size_t t)
{
    double s = 0;
    for (size_t i = 0; i + t < n; i++)
        s += (x[i * stride] - mean) * (x[(i + t) * stride] - mean);
    return s / (double)n;
}

double vivp_diag_iact(const double *x, size_t n, size_t stride)
{
    double mean = column_mean(x, n, stride), c0 = autocov(x, n, stride, mean, 0);
    if (!(c0 > 0))
        return (double)n; /* a chain that never moved: one effective sample */
    double tau = 1.0;
    for (size_t t = 1; t < n / 2; t++) {
        tau += 2.0 * autocov(x, n, stride, mean, t) / c0;
        if ((double)t >= SOKAL_C * tau)
            break;
    }
    return tau > 1.0 / (double)n ? tau : 1.0 / (double)n;
}

double vivp_diag_split_rhat(const double *const *x, int nch, size_t n, size_t stride)
{
    size_t L = n / 2;
    int mh = 2 * nch;
    double w = 0, bsum = 0, bsq = 0;
    for (int j = 0; j < mh; j++) {
        const double *h = x[j / 2] + (j % 2 ? (n - L) * stride : 0);
        double mj = column_mean(h, L, stride), s = 0;
        for (size_t i = 0; i < L; i++)
            s += (h[i * stride] - mj) * (h[i * stride] - mj);
        w += s / (double)(L - 1);
        bsum += mj;
        bsq += mj * mj;
    }
    w /= mh;
    double bmean = bsum / mh, b = (double)L * (bsq - mh * bmean * bmean) / (mh - 1);
    if (b < 0)
        b = 0; /* rounding */
    if (!(w > 0))
        return b > 0 ? INFINITY : 1.0;
    double var = (double)(L - 1) / (double)L * w + b / (double)L;
    return sqrt(var / w);
}

/* Variance of the mean of a segment: var * tau / n (the spectral density at 0). */
static double mean_var(const double *x, size_t n, size_t stride, double *mean)
{
    *mean = column_mean(x, n, stride);
    double c0 = autocov(x, n, stride, *mean, 0) * (double)n / (double)(n - 1);
    return c0 * vivp_diag_iact(x, n, stride) / (double)n;
}

double vivp_diag_geweke(const double *x, size_t n, size_t stride)
{
    size_t na = n / 10, nb = n / 2;
    if (na < 2)
        return NAN; /* too short to compare a first tenth with anything */
    double ma, mb;
    double va = mean_var(x, na, stride, &ma);
    double vb = mean_var(x + (n - nb) * stride, nb, stride, &mb);
    if (!(va + vb > 0))
        return 0.0;
    return (ma - mb) / sqrt(va + vb);
}

/* ------------------------------------------------------ public wrappers */

int viv_mcmc_iact(const double *x, size_t n, double *tau)
{
    if (!x || !tau)
        return vivp_fail_null(NULL, __func__, x ? "tau" : "x");
    if (n < 4)
        return vivp_fail(NULL, VIV_EINVAL, "%s: n = %zu below 4", __func__, n);
    if (!vivp_all_finite(x, n))
        return vivp_fail(NULL, VIV_EINVAL, "%s: x is not finite", __func__);
    *tau = vivp_diag_iact(x, n, 1);
    return VIV_OK;
}

int viv_mcmc_split_rhat(const double *const *chains, int nchains, size_t n, double *rhat)
{
    if (!chains || !rhat)
        return vivp_fail_null(NULL, __func__, chains ? "rhat" : "chains");
    if (nchains < 1 || n < 4)
        return vivp_fail(NULL, VIV_EINVAL, "%s: nchains = %d below 1 or n = %zu below 4",
                         __func__, nchains, n);
    for (int k = 0; k < nchains; k++) {
        if (!chains[k])
            return vivp_fail(NULL, VIV_EINVAL, "%s: chains[%d] is NULL", __func__, k);
        if (!vivp_all_finite(chains[k], n))
            return vivp_fail(NULL, VIV_EINVAL, "%s: chains[%d] is not finite", __func__, k);
    }
    *rhat = vivp_diag_split_rhat(chains, nchains, n, 1);
    return VIV_OK;
}

int viv_mcmc_geweke(const double *x, size_t n, double *z)
{
    if (!x || !z)
        return vivp_fail_null(NULL, __func__, x ? "z" : "x");
    if (n < 20)
        return vivp_fail(NULL, VIV_EINVAL, "%s: n = %zu below 20", __func__, n);
    if (!vivp_all_finite(x, n))
        return vivp_fail(NULL, VIV_EINVAL, "%s: x is not finite", __func__);
    *z = vivp_diag_geweke(x, n, 1);
    return VIV_OK;
}

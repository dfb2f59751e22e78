/* A small dense Cholesky factorisation for the proposal covariance.  GSL's
 * reports failure through its aborting error handler, so the library has
 * its own, which says "not positive definite" by its return value and can
 * be regularised. */
#include <string.h>

#include "mcmc_impl.h"

int vivp_cholesky(const double *a, int d, double jitter, double *L)
{
    for (int i = 0; i < d; i++) {
        for (int j = 0; j <= i; j++) {
            double s = a[i * d + j];
            if (i == j)
                s += jitter * a[i * d + i];
            for (int k = 0; k < j; k++)
                s -= L[i * d + k] * L[j * d + k];
            if (i == j) {
                if (!(s > 0) || !vivp_finite(s))
                    return -1;
                L[i * d + i] = sqrt(s);
            } else {
                L[i * d + j] = s / L[j * d + j];
            }
        }
        for (int j = i + 1; j < d; j++)
            L[i * d + j] = 0.0;
    }
    return 0;
}

/* Jitter relative to the diagonal: none first, then 1e-12 ... 1e-2 (an
 * adapted covariance is only semi-definite when the chain has moved in
 * fewer than d directions, or by rounding). */
int vivp_cholesky_reg(const double *a, int d, double *L, double *scratch)
{
    if (vivp_cholesky(a, d, 0.0, scratch) != 0) {
        int ok = 0;
        for (double jit = 1e-12; jit <= 1e-2 && !ok; jit *= 100)
            ok = vivp_cholesky(a, d, jit, scratch) == 0;
        if (!ok)
            return -1;
    }
    memcpy(L, scratch, sizeof *L * d * d);
    return 0;
}

void vivp_chol_apply(const double *L, int d, double scale, const double *x, const double *z,
                    double *y)
{
    for (int i = 0; i < d; i++) {
        double s = 0;
        for (int k = 0; k <= i; k++)
            s += L[i * d + k] * z[k];
        y[i] = x[i] + scale * s;
    }
}

/*
 * Still-water modes of the riser host (fe.h): the generalised symmetric
 * eigenproblem K phi = w^2 M phi on the same matrices the march uses, and
 * the Rayleigh damping fixed by two of its modes (docs/riser.md).
 */
#include "fe.h"

#include <math.h>

#include <gsl/gsl_eigen.h>

/* The dense symmetric matrix of a band matrix. */
static gsl_matrix *dense(const gsl_matrix *b)
{
    size_t n = b->size1, kd = b->size2 - 1;
    gsl_matrix *a = gsl_matrix_calloc(n, n);
    if (!a)
        return NULL;
    for (size_t j = 0; j < n; j++)
        for (size_t d = 0; d <= kd && j + d < n; d++) {
            gsl_matrix_set(a, j + d, j, gsl_matrix_get(b, j, d));
            gsl_matrix_set(a, j, j + d, gsl_matrix_get(b, j, d));
        }
    return a;
}

int riser_eigen_freqs(const struct riser_fe *fe, int nmodes, double *f_hz)
{
    size_t n = (size_t)fe->ndof;
    int rc = -1;
    gsl_matrix *k = dense(fe->k), *m = dense(fe->m);
    gsl_vector *eval = gsl_vector_alloc(n);
    gsl_matrix *evec = gsl_matrix_alloc(n, n);
    gsl_eigen_gensymmv_workspace *w = gsl_eigen_gensymmv_alloc(n);

    if (nmodes >= 1 && (size_t)nmodes <= n && k && m && eval && evec && w &&
        gsl_eigen_gensymmv(k, m, eval, evec, w) == 0) {
        gsl_eigen_gensymmv_sort(eval, evec, GSL_EIGEN_SORT_VAL_ASC);
        for (int i = 0; i < nmodes; i++)
            f_hz[i] = sqrt(fmax(gsl_vector_get(eval, (size_t)i), 0.0)) / (2.0 * RISER_PI);
        rc = 0;
    }
    gsl_eigen_gensymmv_free(w);
    gsl_matrix_free(evec);
    gsl_vector_free(eval);
    gsl_matrix_free(m);
    gsl_matrix_free(k);
    return rc;
}

int riser_rayleigh(const struct riser_fe *fe, double zeta, int i, int j, double *alpha,
                   double *beta)
{
    int top = i > j ? i : j;
    double f[64];
    if (i < 1 || j < 1 || top > 64 || top > fe->ndof || riser_eigen_freqs(fe, top, f) != 0)
        return -1;
    double wi = 2.0 * RISER_PI * f[i - 1], wj = 2.0 * RISER_PI * f[j - 1];
    *alpha = 2.0 * zeta * wi * wj / (wi + wj);
    *beta = 2.0 * zeta / (wi + wj);
    return 0;
}

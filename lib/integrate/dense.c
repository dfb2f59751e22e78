/* Dense output: the 4th-order continuous extension of DOPRI5 (HNW II.6,
 * the coefficients d_i of CONTD5). */
#include "integrator_impl.h"

static const double D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
                    D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
                    D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;

/* Called before the step is committed: y is the start, y_new the end,
 * dydt = k1 and k[6] = f(y_new). */
void vivp_dense_build(viv_integrator *ig, double h)
{
    int n = ig->n;
    double *r = ig->rcont, *const *k = ig->k;
    const double *k1 = ig->dydt;
    for (int i = 0; i < n; i++) {
        double dy = ig->y_new[i] - ig->y[i];
        double b = h * k1[i] - dy;
        r[i] = ig->y[i];
        r[n + i] = dy;
        r[2 * n + i] = b;
        r[3 * n + i] = dy - h * k[6][i] - b;
        r[4 * n + i] = h * (D1 * k1[i] + D3 * k[2][i] + D4 * k[3][i] + D5 * k[4][i] +
                            D6 * k[5][i] + D7 * k[6][i]);
    }
}

int viv_integrator_dense(const viv_integrator *ig, double t, double *y)
{
    if (!ig)
        return vivp_fail_null(NULL, __func__, "ig");
    char *err = NULL; /* const handle: viv_last_errmsg() only */
    if (!y)
        return vivp_fail(err, VIV_EINVAL, "viv_integrator_dense: output is NULL");
    if (ig->naccept == 0)
        return vivp_fail(err, VIV_ESTATE, "viv_integrator_dense: no step taken yet");
    double a = ig->dense_t0, b = ig->step_t1;
    if (!vivp_finite(t) || t < fmin(a, b) || t > fmax(a, b))
        return vivp_fail(err, VIV_EINVAL,
                        "viv_integrator_dense: t = %.17g outside the last step [%.17g, %.17g]", t,
                        fmin(a, b), fmax(a, b));
    double theta = (t - a) / ig->dense_h;
    for (int i = 0; i < ig->n; i++)
        y[i] = vivp_dense_component(ig->rcont, ig->n, i, theta);
    return VIV_OK;
}

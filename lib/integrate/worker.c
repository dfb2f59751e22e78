/* The steady-state response of the model (docs/model.md, "Response
 * measures"), measured on the dense output of each step. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "integrator_impl.h"
#include "model/model_impl.h"
#include "response_impl.h"

enum { X = 0, XD = 1, Y = 2, YD = 3, N = VIV_MODEL_NSTATE };

/* Per step of the window: t0, h and the five dense coefficients of y. */
enum { WIN_REC = 7 };

static int model_rhs(double t, const double *s, double *ds, void *coeffs)
{
    (void)t;
    vivp_model_coeffs_rhs(coeffs, s, ds);
    return 0;
}

int vivp_worker_init(viv_worker *w)
{
    memset(w, 0, sizeof *w);
    return viv_integrator_new(&w->ig, N);
}

void vivp_worker_free(viv_worker *w)
{
    viv_integrator_free(w->ig);
    free(w->win);
}

/* Start the worker's integrator on the model at the given initial state. */
static int start(viv_worker *w, const viv_response *r, const viv_model *m, const double *s0,
                 viv_model_coeffs *c)
{
    vivp_model_coeffs_init(m, c);
    viv_integrator *ig = w->ig;
    int rc = viv_integrator_set_tolerances(ig, r->rtol, r->atol);
    if (rc == 0)
        rc = viv_integrator_set_rhs(ig, model_rhs, c);
    if (rc == 0)
        rc = viv_integrator_reset(ig, 0.0, s0);
    /* One limit over the whole run, whether it is stepped by one evolve
     * call or one step call at a time (the window, the samples). */
    ig->max_steps = ig->run_max_steps = r->max_steps;
    return rc;
}

/* The longest step the run-length rule assumes, in natural periods, and
 * the shortest one that must still advance the time at t_end.  Measured on
 * the model at the default tolerances: about 1/200 of a period per step at
 * U_r = 6.4 (docs/integrate.md, "Run limit"). */
#define RUN_PERIODS_PER_STEP_MAX 10.0
#define RUN_PERIODS_PER_STEP_MIN 0.1

int vivp_worker_check_length(const viv_response *r, const viv_model *m, double t_end, char *err)
{
    double tn = 1.0 / vivp_model_natural_frequency(m);
    double least = t_end / (RUN_PERIODS_PER_STEP_MAX * tn);
    if (!(least <= (double)r->max_steps))
        return vivp_fail(err, VIV_EBUDGET,
                        "U_r = %g: a run to t = %g s needs at least %.3g steps (one per %g natural "
                        "periods of %g s), more than the run limit of %ld steps "
                        "(viv_response_set_max_steps)",
                        m->ur, t_end, least, RUN_PERIODS_PER_STEP_MAX, tn, r->max_steps);
    if (!(t_end * DBL_EPSILON < RUN_PERIODS_PER_STEP_MIN * tn))
        return vivp_fail(err, VIV_EBUDGET,
                        "U_r = %g: t = %g s is too large for the time to advance by steps of %g "
                        "natural periods (%g s)",
                        m->ur, t_end, RUN_PERIODS_PER_STEP_MIN, tn);
    return VIV_OK;
}

typedef struct {
    const double *rcont;
    int n, i;
    double target;
} component_probe;

static double component_minus_target(double theta, void *ctx)
{
    const component_probe *p = ctx;
    return vivp_dense_component(p->rcont, p->n, p->i, theta) - p->target;
}

/* Where dense component i (of n) crosses target inside the step, given
 * its values ga at theta = 0 and gb at 1 minus target, of opposite signs. */
static double dense_root(const double *rc, int n, int i, double target, double ga, double gb)
{
    component_probe p = {rc, n, i, target};
    return vivp_root_illinois(component_minus_target, &p, 0.0, ga, 1.0, gb, 1e-14);
}

/* Extend [lo, hi] of component i by its extrema inside the step: zeros of
 * the dense output of its rate (component i + 1). */
static void extrema(const viv_integrator *ig, int i, double *lo, double *hi)
{
    double va = ig->rcont[i + 1], vb = ig->y[i + 1];
    double end = ig->y[i];
    *lo = fmin(*lo, end);
    *hi = fmax(*hi, end);
    if ((va < 0) == (vb < 0) || va == 0 || vb == 0)
        return;
    double theta = dense_root(ig->rcont, N, i + 1, 0.0, va, vb);
    double v = vivp_dense_component(ig->rcont, N, i, theta);
    *lo = fmin(*lo, v);
    *hi = fmax(*hi, v);
}

/* Exact integral of the dense output of component i over the step. */
static double step_integral(const viv_integrator *ig, int i)
{
    const double *r = ig->rcont;
    return ig->dense_h * (r[i] + r[N + i] / 2 + r[2 * N + i] / 6 + r[3 * N + i] / 12 +
                          r[4 * N + i] / 30);
}

static int keep_step(viv_worker *w)
{
    if (w->win_len + WIN_REC > w->win_cap) {
        size_t cap = w->win_cap ? 2 * w->win_cap : 1024 * WIN_REC;
        double *p = vivp_realloc(w->win, cap * sizeof *p);
        if (!p)
            return VIV_ENOMEM;
        w->win = p;
        w->win_cap = cap;
    }
    const viv_integrator *ig = w->ig;
    double *rec = w->win + w->win_len;
    rec[0] = ig->dense_t0;
    rec[1] = ig->dense_h;
    for (int k = 0; k < 5; k++)
        rec[2 + k] = ig->rcont[k * N + Y];
    w->win_len += WIN_REC;
    return VIV_OK;
}

/* Up-crossings of y - ymean over the stored window: their frequency. */
static double crossing_frequency(const viv_worker *w, double ymean)
{
    long count = 0;
    double first = 0, last = 0;
    for (size_t k = 0; k < w->win_len; k += WIN_REC) {
        const double *rec = w->win + k, *coef = rec + 2; /* one component, stride 1 */
        double ga = coef[0] - ymean, gb = coef[0] + coef[1] - ymean;
        if (!(ga < 0 && gb >= 0))
            continue;
        double theta = gb == 0 ? 1.0 : dense_root(coef, 1, 0, ymean, ga, gb);
        double t = rec[0] + theta * rec[1];
        if (count == 0)
            first = t;
        last = t;
        count++;
    }
    return count >= 2 ? (double)(count - 1) / (last - first) : 0.0;
}

static int fail_at(char *err, const viv_model *m, const viv_integrator *ig, int rc)
{
    return vivp_fail(err, rc, "U_r = %g: %s", m->ur, viv_integrator_errmsg(ig));
}

int vivp_worker_measure(viv_worker *w, const viv_response *r, const viv_model *m,
                       const double *s0, double out[VIV_NMEASURES], double *final, char *err)
{
    viv_model_coeffs c;
    viv_integrator *ig = w->ig;
    int rc = vivp_worker_check_length(r, m, r->t_end, err);
    if (rc)
        return rc;
    rc = start(w, r, m, s0, &c);
    double t_w = r->t_end - r->window;
    if (rc == 0 && t_w > 0) {
        ig->dense_off = 1; /* nothing is measured before the window */
        rc = viv_integrator_evolve(ig, t_w);
        ig->dense_off = 0;
    }
    if (rc) {
        w->nfev += ig->nfev;
        return fail_at(err, m, ig, rc);
    }
    double xlo = ig->y[X], xhi = xlo, ylo = ig->y[Y], yhi = ylo, xint = 0, yint = 0;
    w->win_len = 0;
    while (ig->t < r->t_end) {
        if ((rc = viv_integrator_step(ig, r->t_end)) != 0)
            break;
        extrema(ig, X, &xlo, &xhi);
        extrema(ig, Y, &ylo, &yhi);
        xint += step_integral(ig, X);
        yint += step_integral(ig, Y);
        if ((rc = keep_step(w)) != 0) {
            vivp_fail(ig->err, rc, "out of memory at t = %g", ig->t);
            break;
        }
    }
    w->nfev += ig->nfev;
    if (rc)
        return fail_at(err, m, ig, rc);
    double D = m->p[P_D];
    out[VIV_AX_D] = (xhi - xlo) / (2 * D);
    out[VIV_AY_D] = (yhi - ylo) / (2 * D);
    out[VIV_FY_FN] = crossing_frequency(w, yint / r->window) / vivp_model_natural_frequency(m);
    out[VIV_XMEAN_D] = xint / r->window / D;
    if (final)
        memcpy(final, ig->y, N * sizeof *final);
    return VIV_OK;
}

int vivp_worker_sample(viv_worker *w, const viv_response *r, const viv_model *m,
                      const double *times, size_t n, double *states, char *err)
{
    viv_model_coeffs c;
    viv_integrator *ig = w->ig;
    int rc = n ? vivp_worker_check_length(r, m, times[n - 1], err) : VIV_OK;
    if (rc)
        return rc;
    rc = start(w, r, m, m->s0, &c);
    size_t k = 0;
    while (rc == 0 && k < n && times[k] <= 0.0)
        memcpy(states + N * k++, m->s0, N * sizeof *states);
    while (rc == 0 && k < n) {
        if ((rc = viv_integrator_step(ig, times[n - 1])) != 0)
            break;
        while (k < n && times[k] <= ig->t) {
            double theta = (times[k] - ig->dense_t0) / ig->dense_h;
            for (int i = 0; i < N; i++)
                states[N * k + i] = vivp_dense_component(ig->rcont, N, i, theta);
            k++;
        }
    }
    w->nfev += ig->nfev;
    return rc ? fail_at(err, m, ig, rc) : VIV_OK;
}

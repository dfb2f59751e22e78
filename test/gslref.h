/* An independent reference for the VIV model, built on GSL's gsl_odeiv2.
 *
 * Shared by test/test_response.c and test/bench/bench_integrate.c.  The
 * right-hand side is coded here straight from the equations of
 * docs/model.md (never from lib/model/rhs.c), with the seed's
 * default parameters from docs/model.md's table.  GSL has no dense output, so
 * the response measures are taken as docs/integrate.md ("How fast") describes:
 * the driver steps to output times sampled uniformly across the window
 * [T - T_w, T], and each extremum is refined by the parabola through the
 * extreme sample and its two neighbours.
 *
 * Callers must call gsl_set_error_handler_off() first: GSL failures are
 * then returned as status codes (test and bench programs only).
 */
#ifndef VIV_GSLREF_H
#define VIV_GSLREF_H

#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#define GSLREF_PI 3.14159265358979323846
#define GSLREF_N 8

/* Coupling forms of docs/model.md: c = (x'', y''), W (x', y') or W^2 (x, y). */
enum { GSLREF_ACCELERATION, GSLREF_VELOCITY, GSLREF_DISPLACEMENT };

/* The model: parameters (docs/model.md names), the reduced velocity, and the
 * quantities derived from them; nfev counts right-hand-side calls. */
typedef struct {
    double D, rho, ms, ma, rs, h, St, CL0, CD0, CDfl, Ax, Ay, ex, ey, K;
    double ur;
    int coupling;
    double m, fn, U, W; /* total mass, f_n [Hz], flow speed, Omega_F */
    long nfev;
} gslref_model;

/* Recompute the derived quantities after changing a parameter or ur. */
static inline void gslref_model_update(gslref_model *p)
{
    p->m = p->ms + p->ma;
    p->fn = sqrt(p->h / p->m) / (2 * GSLREF_PI);
    p->U = p->ur * p->fn * p->D;
    p->W = 2 * GSLREF_PI * p->St * p->U / p->D;
}

/* The seed defaults of docs/model.md's parameter table, acceleration coupling. */
static inline void gslref_model_default(gslref_model *p, double ur)
{
    static const gslref_model seed = {
        .D = 0.0381, .rho = 1000, .ms = 6.72, .ma = 1.14, .rs = 0.0913, .h = 1076,
        .St = 0.19, .CL0 = 0.3, .CD0 = 0.12, .CDfl = 0.2, .Ax = 8, .Ay = 18,
        .ex = 0.3, .ey = 0.03, .K = 1, .coupling = GSLREF_ACCELERATION};
    *p = seed;
    p->ur = ur;
    gslref_model_update(p);
}

/* The default initial state of docs/model.md: (0, 0, 0, 0, 2, 0, 2, 0). */
static inline void gslref_initial_state(double s[GSLREF_N])
{
    for (int i = 0; i < GSLREF_N; i++)
        s[i] = 0;
    s[4] = s[6] = 2;
}

/* Equations (1)-(4) of docs/model.md with GSL's callback signature. */
static inline int gslref_rhs(double t, const double s[], double ds[], void *params)
{
    gslref_model *p = params;
    double x = s[0], xd = s[1], y = s[2], yd = s[3], w = s[4], wd = s[5], q = s[6],
           qd = s[7];
    (void)t;
    p->nfev++;
    /* relative flow (U - x', -y'); drag along it, lift across it */
    double ux = p->U - xd;
    double ur = sqrt(ux * ux + yd * yd);
    double cl = p->CL0 * q / 2;
    double cd = p->CD0 * (1 + p->K * q * q) + p->CDfl * w / 2;
    double fx = 0.5 * p->rho * p->D * ur * (cd * ux + cl * yd);
    double fy = 0.5 * p->rho * p->D * ur * (cl * ux - cd * yd);
    double xdd = (fx - p->rs * xd - p->h * x) / p->m;
    double ydd = (fy - p->rs * yd - p->h * y) / p->m;
    double cx = xdd, cy = ydd;
    if (p->coupling == GSLREF_VELOCITY) {
        cx = p->W * xd;
        cy = p->W * yd;
    } else if (p->coupling == GSLREF_DISPLACEMENT) {
        cx = p->W * p->W * x;
        cy = p->W * p->W * y;
    }
    ds[0] = xd;
    ds[1] = xdd;
    ds[2] = yd;
    ds[3] = ydd;
    ds[4] = wd;
    ds[5] = -2 * p->ex * p->W * (w * w - 1) * wd - 4 * p->W * p->W * w + p->Ax / p->D * cx;
    ds[6] = qd;
    ds[7] = -p->ey * p->W * (q * q - 1) * qd - p->W * p->W * q + p->Ay / p->D * cy;
    return GSL_SUCCESS;
}

/* How GSL integrates: stepper, tolerances (GSL's standard control,
 * D_i = atol + rtol |y_i|), and samples per second across the window. */
typedef struct {
    const gsl_odeiv2_step_type *type;
    double rtol, atol, rate;
} gslref_opts;

/* A GSL driver for the model, or NULL when out of memory. */
static inline gsl_odeiv2_driver *gslref_driver(gslref_model *p, const gslref_opts *o,
                                               gsl_odeiv2_system *sys)
{
    sys->function = gslref_rhs;
    sys->jacobian = NULL;
    sys->dimension = GSLREF_N;
    sys->params = p;
    return gsl_odeiv2_driver_alloc_y_new(sys, o->type, 1e-4, o->atol, o->rtol);
}

/* Integrate from s (at t = 0) to t_end in place, with no output. */
static inline int gslref_final(gslref_model *p, const gslref_opts *o, double t_end,
                               double s[GSLREF_N])
{
    gsl_odeiv2_system sys;
    gsl_odeiv2_driver *d = gslref_driver(p, o, &sys);
    if (!d)
        return GSL_ENOMEM;
    double t = 0;
    int rc = gsl_odeiv2_driver_apply(d, &t, t_end, s);
    gsl_odeiv2_driver_free(d);
    return rc;
}

/* The states at times[0..n-1] (non-decreasing, >= 0) from the default
 * initial state, row by row into states (n * 8 values). */
static inline int gslref_sample(gslref_model *p, const gslref_opts *o, const double *times,
                                size_t n, double *states)
{
    gsl_odeiv2_system sys;
    gsl_odeiv2_driver *d = gslref_driver(p, o, &sys);
    if (!d)
        return GSL_ENOMEM;
    double t = 0, s[GSLREF_N];
    int rc = GSL_SUCCESS;
    gslref_initial_state(s);
    for (size_t k = 0; k < n && rc == GSL_SUCCESS; k++) {
        if (times[k] > t)
            rc = gsl_odeiv2_driver_apply(d, &t, times[k], s);
        for (int i = 0; i < GSLREF_N; i++)
            states[k * GSLREF_N + i] = s[i];
    }
    gsl_odeiv2_driver_free(d);
    return rc;
}

/* The largest (sign = +1) or smallest (-1) value of uniformly spaced
 * samples v[0..m], each interior extremum refined by the vertex of the
 * parabola through it and its neighbours. */
static inline double gslref_extreme(const double *v, size_t m, double sign)
{
    double best = fmax(sign * v[0], sign * v[m]); /* in sign * v */
    for (size_t k = 1; k < m; k++) {
        double a = sign * v[k - 1], b = sign * v[k], c = sign * v[k + 1];
        if (b < a || b < c)
            continue;
        double d1 = 0.5 * (c - a), d2 = c - 2 * b + a;
        double vertex = d2 < 0 ? b - d1 * d1 / (2 * d2) : b;
        best = fmax(best, vertex);
    }
    return sign * best;
}

/* Trapezoidal mean of uniformly spaced samples v[0..m]. */
static inline double gslref_mean(const double *v, size_t m)
{
    double sum = 0.5 * (v[0] + v[m]);
    for (size_t k = 1; k < m; k++)
        sum += v[k];
    return sum / (double)m;
}

/* Up-crossing frequency of v - mean (linear interpolation between
 * samples dt apart, the first at t0); 0 with fewer than two crossings. */
static inline double gslref_crossing_frequency(const double *v, size_t m, double mean,
                                               double t0, double dt)
{
    long count = 0;
    double first = 0, last = 0;
    for (size_t k = 0; k < m; k++) {
        double a = v[k] - mean, b = v[k + 1] - mean;
        if (!(a < 0 && b >= 0))
            continue;
        last = t0 + dt * ((double)k + a / (a - b));
        if (count++ == 0)
            first = last;
    }
    return count >= 2 ? (double)(count - 1) / (last - first) : 0.0;
}

/* The measures of docs/model.md, and the work GSL did for them. */
typedef struct {
    double ax_d, ay_d, fy_fn, xmean_d;
    double final[GSLREF_N]; /* state at t_end */
    long nfev;
} gslref_result;

/* Run from the default initial state to t_end and measure over the last
 * `window` seconds, sampled at o->rate per second. */
static inline int gslref_response(gslref_model *p, const gslref_opts *o, double t_end,
                                  double window, gslref_result *res)
{
    size_t m = (size_t)ceil(window * o->rate);
    double dt = window / (double)m, t_w = t_end - window, t = 0;
    double *x = malloc((m + 1) * sizeof *x), *y = malloc((m + 1) * sizeof *y);
    gsl_odeiv2_system sys;
    gsl_odeiv2_driver *d = x && y ? gslref_driver(p, o, &sys) : NULL;
    int rc = d ? GSL_SUCCESS : GSL_ENOMEM;
    double *s = res->final;
    gslref_initial_state(s);
    p->nfev = 0;
    for (size_t k = 0; k <= m && rc == GSL_SUCCESS; k++) {
        double tk = k == m ? t_end : t_w + dt * (double)k;
        if (tk > t)
            rc = gsl_odeiv2_driver_apply(d, &t, tk, s);
        x[k] = s[0];
        y[k] = s[2];
    }
    if (rc == GSL_SUCCESS) {
        double ymean = gslref_mean(y, m);
        res->ax_d = (gslref_extreme(x, m, 1) - gslref_extreme(x, m, -1)) / (2 * p->D);
        res->ay_d = (gslref_extreme(y, m, 1) - gslref_extreme(y, m, -1)) / (2 * p->D);
        res->fy_fn = gslref_crossing_frequency(y, m, ymean, t_w, dt) / p->fn;
        res->xmean_d = gslref_mean(x, m) / p->D;
    }
    res->nfev = p->nfev;
    if (d)
        gsl_odeiv2_driver_free(d);
    free(x);
    free(y);
    return rc;
}

#endif

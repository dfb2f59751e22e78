/* The Dormand-Prince 5(4) step, its error norm and step-size control
 * (Hairer, Norsett & Wanner, Solving ODEs I, II.4-II.5, code DOPRI5). */
#include <math.h>
#include <string.h>

#include "integrator_impl.h"

/* Butcher tableau. */
static const double C2 = 1.0 / 5, C3 = 3.0 / 10, C4 = 4.0 / 5, C5 = 8.0 / 9;
static const double A21 = 1.0 / 5;
static const double A31 = 3.0 / 40, A32 = 9.0 / 40;
static const double A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9;
static const double A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561,
                    A54 = -212.0 / 729;
static const double A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247,
                    A64 = 49.0 / 176, A65 = -5103.0 / 18656;
static const double A71 = 35.0 / 384, A73 = 500.0 / 1113, A74 = 125.0 / 192,
                    A75 = -2187.0 / 6784, A76 = 11.0 / 84;
/* Error weights: 5th-order minus embedded 4th-order solution. */
static const double E1 = 71.0 / 57600, E3 = -71.0 / 16695, E4 = 71.0 / 1920,
                    E5 = -17253.0 / 339200, E6 = 22.0 / 525, E7 = -1.0 / 40;

/* Step-size control: safety factor, growth and shrink bounds, and the
 * PI exponents of DOPRI5 (beta = 0.04). */
static const double SAFETY = 0.9, GROW_MAX = 10.0, SHRINK_MAX = 0.2, BETA = 0.04;
/* The controller's exponent on the current error, and the floor on the
 * previous error it remembers (as a log). */
static const double EXPO1 = 0.2 - 0.75 * 0.04;
#define ERR_PREV_MIN 1e-4

int vivp_integrator_call_f(viv_integrator *ig, double t, const double *y, double *dydt)
{
    ig->nfev++;
    int rc = ig->f(t, y, dydt, ig->user);
    if (rc < 0)
        return vivp_fail(ig->err, VIV_ECALLBACK, "right-hand side returned %d at t = %.17g", rc,
                        t);
    return rc; /* 0, or > 0: retry with a smaller step */
}

static double scale(const viv_integrator *ig, int i, double a, double b)
{
    double atol = ig->atol_vec ? ig->atol_vec[i] : ig->atol;
    double fa = fabs(a), fb = fabs(b);
    /* Not fmax(): without -ffinite-math-only it is a libm call, once per
     * component per step; the two differ only for NaN, and a NaN here
     * makes the error norm NaN anyway (it comes from the stages). */
    return atol + ig->rtol * (fa > fb ? fa : fb);
}

/* x / sk for a weight sk >= 0.  A zero weight (atol = 0 on a component
 * that is exactly zero) asks for an exact zero: 0 / 0 counts as met, any
 * other value as infinitely too large (the step shrinks, it is not NaN). */
static double scaled(double x, double sk)
{
    if (sk > 0)
        return x / sk;
    return x == 0 ? 0.0 : INFINITY;
}

/* Automatic initial step (HNW II.4, "Starting step size"). */
static double initial_step(viv_integrator *ig, double dir, int *rc)
{
    int n = ig->n;
    double d0 = 0, d1 = 0, d2 = 0, h;
    for (int i = 0; i < n; i++) {
        double sk = scale(ig, i, ig->y[i], 0), a = scaled(ig->y[i], sk),
               b = scaled(ig->dydt[i], sk);
        d0 += a * a;
        d1 += b * b;
    }
    d0 = sqrt(d0 / n);
    d1 = sqrt(d1 / n);
    h = (d0 < 1e-10 || d1 < 1e-10) ? 1e-6 : 0.01 * d0 / d1;
    h = fmin(h, ig->hmax);
    for (int i = 0; i < n; i++)
        ig->y_stage[i] = ig->y[i] + dir * h * ig->dydt[i];
    *rc = vivp_integrator_call_f(ig, ig->t + dir * h, ig->y_stage, ig->k[1]);
    if (*rc != 0)
        return h * 1e-3;
    for (int i = 0; i < n; i++) {
        double sk = scale(ig, i, ig->y[i], 0);
        double diff = scaled(ig->k[1][i] - ig->dydt[i], sk);
        d2 += diff * diff;
    }
    d2 = sqrt(d2 / n) / h;
    double dmax = fmax(d1, d2);
    double h1 = dmax <= 1e-15 ? fmax(1e-6, h * 1e-3) : pow(0.01 / dmax, 1.0 / 5.0);
    h = fmin(fmin(100 * h, h1), ig->hmax);
    return vivp_finite(h) && h > 0 ? h : 1e-6;
}

/* Stages 2..7 and the trial solution y_new for step h; k[0] is dydt. */
static int stages(viv_integrator *ig, double h)
{
    int n = ig->n, rc;
    double t = ig->t, *y = ig->y, *ys = ig->y_stage, **k = ig->k;
    const double *k1 = ig->dydt;
#define STAGE(C, EXPR, OUT)                                                                      \
    do {                                                                                         \
        for (int i = 0; i < n; i++)                                                              \
            ys[i] = y[i] + h * (EXPR);                                                           \
        if ((rc = vivp_integrator_call_f(ig, t + (C) * h, ys, OUT)) != 0)                        \
            return rc;                                                                           \
    } while (0)
    STAGE(C2, A21 * k1[i], k[1]);
    STAGE(C3, A31 * k1[i] + A32 * k[1][i], k[2]);
    STAGE(C4, A41 * k1[i] + A42 * k[1][i] + A43 * k[2][i], k[3]);
    STAGE(C5, A51 * k1[i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i], k[4]);
    STAGE(1.0, A61 * k1[i] + A62 * k[1][i] + A63 * k[2][i] + A64 * k[3][i] + A65 * k[4][i],
          k[5]);
#undef STAGE
    for (int i = 0; i < n; i++)
        ig->y_new[i] = y[i] + h * (A71 * k1[i] + A73 * k[2][i] + A74 * k[3][i] +
                                   A75 * k[4][i] + A76 * k[5][i]);
    return vivp_integrator_call_f(ig, t + h, ig->y_new, k[6]);
}

/* RMS of the scaled error estimate: NaN when the stages or the solution
 * are not finite, +Inf when the tolerance asks for more than doubles hold
 * (the step is then rejected and shrinks until VIV_ESTEP). */
static double error_norm(const viv_integrator *ig, double h)
{
    int n = ig->n;
    double *const *k = ig->k;
    const double *k1 = ig->dydt;
    double sum = 0;
    for (int i = 0; i < n; i++) {
        double e = h * (E1 * k1[i] + E3 * k[2][i] + E4 * k[3][i] + E5 * k[4][i] +
                        E6 * k[5][i] + E7 * k[6][i]);
        if (!vivp_finite(e) || !vivp_finite(ig->y_new[i]))
            return NAN;
        double r = scaled(e, scale(ig, i, ig->y[i], ig->y_new[i]));
        sum += r * r;
    }
    return sqrt(sum / n);
}

/* Accept the trial step: dense coefficients, then advance (FSAL). */
static void accept(viv_integrator *ig, double h)
{
    if (!ig->dense_off || ig->nevents > 0)
        vivp_dense_build(ig, h);
    ig->dense_t0 = ig->t;
    ig->dense_h = h;
    ig->t += h;
    ig->step_t1 = ig->t;
    double *tmp = ig->y;
    ig->y = ig->y_new;
    ig->y_new = tmp;
    tmp = ig->dydt;
    ig->dydt = ig->k[6];
    ig->k[6] = tmp;
    ig->naccept++;
}

static int nonfinite(viv_integrator *ig, double t)
{
    return vivp_fail(ig->err, VIV_ENONFINITE,
                    "non-finite state or derivative in the step from t = %.17g", t);
}

/* Take the trial step hs (signed) as accepted, landing exactly on t_end
 * when it is the last one. */
static void accept_step(viv_integrator *ig, double hs, int last, double t_end)
{
    accept(ig, hs);
    if (last)
        ig->t = ig->step_t1 = t_end;
}

static int too_many_steps(viv_integrator *ig)
{
    if (ig->run_max_steps > 0 && ig->steps_end == ig->run_max_steps)
        return vivp_fail(ig->err, VIV_EMAXSTEPS,
                        "run limit of %ld steps reached at t = %.17g (viv_response_set_max_steps)",
                        ig->run_max_steps, ig->t);
    return vivp_fail(ig->err, VIV_EMAXSTEPS, "maximum of %ld steps reached at t = %.17g",
                    ig->max_steps, ig->t);
}

/* Fixed step: no error control, the last step shortened onto t_end. */
static int fixed_step(viv_integrator *ig, double t_end)
{
    double span = fabs(t_end - ig->t);
    int last = ig->h_fixed >= span * (1 - 1e-12);
    double hs = last ? t_end - ig->t : (t_end > ig->t ? ig->h_fixed : -ig->h_fixed);
    if (ig->naccept + ig->nreject >= ig->steps_end)
        return too_many_steps(ig);
    int rc = stages(ig, hs);
    if (rc > 0)
        return vivp_fail(ig->err, VIV_ECALLBACK,
                        "right-hand side asked for a smaller step at t = %.17g in fixed-step mode",
                        ig->t);
    if (rc < 0)
        return rc;
    if (!vivp_all_finite(ig->y_new, ig->n) || !vivp_all_finite(ig->k[6], ig->n))
        return nonfinite(ig, ig->t);
    accept_step(ig, hs, last, t_end);
    return VIV_OK;
}

int vivp_dopri5_step(viv_integrator *ig, double t_end)
{
    if (ig->h_fixed > 0)
        return fixed_step(ig, t_end);
    double dir = t_end > ig->t ? 1.0 : -1.0;
    double span = fabs(t_end - ig->t);
    double h = fabs(ig->h_next);
    int rc = 0;
    if (h == 0) {
        h = ig->h_initial > 0 ? ig->h_initial : initial_step(ig, dir, &rc);
        if (rc < 0)
            return rc;
    }
    for (;;) {
        if (ig->naccept + ig->nreject >= ig->steps_end)
            return too_many_steps(ig);
        h = fmin(h, ig->hmax);
        int last = h >= span * (1 - 1e-12);
        if (h < ig->hmin && !last)
            return vivp_fail(ig->err, VIV_ESTEP, "step size %.3g below hmin = %.3g at t = %.17g",
                            h, ig->hmin, ig->t);
        double hs = last ? t_end - ig->t : dir * h;
        if (ig->t + hs == ig->t)
            return vivp_fail(ig->err, VIV_ESTEP, "step size %.3g too small at t = %.17g", h,
                            ig->t);
        rc = stages(ig, hs);
        if (rc < 0)
            return rc;
        double err = rc > 0 ? INFINITY : error_norm(ig, fabs(hs));
        if (rc == 0 && isnan(err))
            return nonfinite(ig, ig->t);
        if (err <= 1.0) {
            /* PI controller with DOPRI5's constants:
             * fac = err^EXPO1 / err_prev^BETA / SAFETY, taken from logs
             * (one log and one exp per step instead of two pow calls,
             * which cost ~12% of a run on the model; equal to rounding). */
            double log_err = log(err);
            double fac = exp(EXPO1 * log_err - BETA * ig->log_err_prev) / SAFETY;
            fac = fmin(1.0 / SHRINK_MAX, fmax(1.0 / GROW_MAX, fac));
            double h_new = fabs(hs) / fac;
            if (ig->rejected)
                h_new = fmin(h_new, fabs(hs));
            if (last) /* a step cut short to land on t_end says little */
                h_new = fmax(h_new, fabs(ig->h_next));
            ig->log_err_prev = err > ERR_PREV_MIN ? log_err : log(ERR_PREV_MIN);
            ig->rejected = 0;
            ig->h_next = dir * h_new;
            accept_step(ig, hs, last, t_end);
            return VIV_OK;
        }
        ig->nreject++;
        ig->rejected = 1;
        if (rc > 0)
            h = fabs(hs) * 0.5; /* the callback asked for a smaller step */
        else /* err^EXPO1 from a log and an exp, as above: rejections are ~20% of
              * the steps on the model at lock-in, and pow cost 2.5% of a run */
            h = fabs(hs) / fmin(1.0 / SHRINK_MAX, exp(EXPO1 * log(err)) / SAFETY);
    }
}

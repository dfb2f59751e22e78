/* Event location: sign changes of user functions g(t, y), found on the
 * dense output of each accepted step by the Illinois method. */
#include <math.h>

#include "integrator_impl.h"

typedef struct {
    viv_integrator *ig;
    const viv_event *ev;
    double *y; /* scratch for the dense state */
} event_probe;

/* g at theta inside the last step, on the dense output. */
static double g_at(double theta, void *ctx)
{
    event_probe *p = ctx;
    viv_integrator *ig = p->ig;
    for (int i = 0; i < ig->n; i++)
        p->y[i] = vivp_dense_component(ig->rcont, ig->n, i, theta);
    return p->ev->g(ig->dense_t0 + theta * ig->dense_h, p->y, p->ev->user);
}

/* The event's zero in theta on [a, b], on b's side so that g there already
 * has its new sign; about 1e-12 relative in time. */
static double locate(viv_integrator *ig, const viv_event *ev, double a, double ga, double b,
                     double gb)
{
    event_probe p = {ig, ev, ig->y_stage};
    double tol = 1e-12 * fmax(1.0, fabs(ig->dense_t0 / ig->dense_h));
    return vivp_root_illinois(g_at, &p, a, ga, b, gb, tol);
}

int vivp_events_init(viv_integrator *ig)
{
    for (int j = 0; j < ig->nevents; j++) {
        viv_event *ev = &ig->events[j];
        ev->g_prev = ev->g(ig->t, ig->y, ev->user);
        if (!vivp_finite(ev->g_prev))
            return vivp_fail(ig->err, VIV_ENONFINITE, "event %d is not finite at t = %.17g", j,
                            ig->t);
    }
    return VIV_OK;
}

/* The direction of a sign change from gp to gn that event ev watches, or 0. */
static int crossing(const viv_event *ev, double gp, double gn)
{
    if (ev->direction >= 0 && gp < 0 && gn >= 0)
        return 1;
    if (ev->direction <= 0 && gp > 0 && gn <= 0)
        return -1;
    return 0;
}

/* Truncate the step just taken at theta (event where the run stops). */
static int stop_at(viv_integrator *ig, double theta, const double *y_event)
{
    for (int i = 0; i < ig->n; i++)
        ig->y[i] = y_event[i];
    ig->t = ig->step_t1 = ig->dense_t0 + theta * ig->dense_h;
    int rc = vivp_integrator_call_f(ig, ig->t, ig->y, ig->dydt);
    if (rc != 0)
        return rc < 0 ? rc : vivp_fail(ig->err, VIV_ECALLBACK,
                                      "right-hand side refused the event state at t = %.17g",
                                      ig->t);
    return VIV_OK;
}

int vivp_events_after_step(viv_integrator *ig)
{
    if (ig->nevents == 0)
        return VIV_OK;
    /* The earliest crossing along the step decides; the rest of the step
     * is only used when the handler lets the run go on. */
    double *y = ig->y_new; /* free scratch after the step is accepted */
    double done = 0.0;     /* theta up to which events are reported */
    int stopped = 0;
    for (;;) {
        int first = -1, first_dir = 0;
        double first_theta = 2.0;
        for (int j = 0; j < ig->nevents; j++) {
            viv_event *ev = &ig->events[j];
            double ga = done == 0.0 ? ev->g_prev : g_at(done, &(event_probe){ig, ev, y});
            double gb = ev->g(ig->t, ig->y, ev->user);
            if (!vivp_finite(gb) || !vivp_finite(ga))
                return vivp_fail(ig->err, VIV_ENONFINITE, "event %d is not finite near t = %.17g",
                                j, ig->t);
            int dir = crossing(ev, ga, gb);
            if (!dir)
                continue;
            double theta = locate(ig, ev, done, ga, 1.0, gb);
            if (theta < first_theta) {
                first = j;
                first_theta = theta;
                first_dir = dir;
            }
        }
        if (first < 0)
            break;
        ig->nevent_hits++;
        double te = ig->dense_t0 + first_theta * ig->dense_h;
        for (int i = 0; i < ig->n; i++)
            y[i] = vivp_dense_component(ig->rcont, ig->n, i, first_theta);
        int act = ig->handler ? ig->handler(first, te, y, first_dir, ig->handler_user) : 0;
        if (act < 0)
            return vivp_fail(ig->err, VIV_ECALLBACK, "event handler returned %d at t = %.17g", act,
                            te);
        if (act > 0) {
            int rc = stop_at(ig, first_theta, y);
            if (rc)
                return rc;
            stopped = 1;
            break;
        }
        if (first_theta >= 1.0)
            break;
        done = first_theta;
    }
    for (int j = 0; j < ig->nevents; j++)
        ig->events[j].g_prev = ig->events[j].g(ig->t, ig->y, ig->events[j].user);
    return stopped ? VIV_INTEGRATOR_STOPPED : VIV_OK;
}

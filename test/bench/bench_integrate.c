/* make bench: libviv's Dormand-Prince integrator against GSL's rkf45,
 * rkck and rk8pd on the VIV model, side by side in the same run,
 * single-threaded (docs/integrate.md, "How fast").
 *
 *  1. The job: the 200 s run at U_r = 3, 5, 6.4, 7, 10 and its ay_d.
 *     libviv measures on its dense output (viv_response_compute); GSL
 *     steps to output times sampled across the window and refines each
 *     extremum by a parabola (test/gslref.h).  Every GSL method is tried
 *     at several tolerances and sampling rates; for each error level the
 *     cheapest GSL setting that reaches it is kept.
 *  2. The integrator alone: 0 -> 200 s with no output, the final state
 *     against a tight reference.  Both sides integrate the same
 *     right-hand side (gslref_rhs), so only the integrators differ.
 *
 * Errors are always achieved errors against a tight reference (GSL rk8pd
 * at rtol 1e-13), never the requested rtol.  Ratios are GSL seconds over
 * libviv seconds at the same error: above 1, libviv is faster.  Seconds
 * are the thread's CPU time, best of interleaved rounds, so that other
 * jobs on the machine shift every method alike.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../gslref.h"
#include "benchutil.h"
#include "viv.h"

static const double URS[] = {3, 5, 6.4, 7, 10};
enum { NUR = sizeof URS / sizeof *URS };
static const double T_END = 200, WINDOW = 50;
/* atol = 1e-3 rtol for every method: x and y are of order 1e-3 to 1e-2 m,
 * so the relative part of the tolerance governs every component. */
static const double ATOL_PER_RTOL = 1e-3;

/* The tight references: GSL rk8pd; at 10000/s its sampling error is ~5e-11. */
static const double REF_RTOL = 1e-13, REF_RATE = 10000;

enum { LIBVIV, RKF45, RKCK, RK8PD, NMETHOD };
static const char *const METHOD_NAME[NMETHOD] = {"libviv", "rkf45", "rkck", "rk8pd"};

static const gsl_odeiv2_step_type *gsl_type(int method)
{
    return method == RKF45 ? gsl_odeiv2_step_rkf45
           : method == RKCK ? gsl_odeiv2_step_rkck
                            : gsl_odeiv2_step_rk8pd;
}

/* Requested tolerances: from 1e-4 down, two per decade for GSL, four for
 * libviv, whose tolerance is its only knob: GSL also chooses its sampling
 * rate of the window (samples per second), from 50 up, eight per decade
 * (its sampling error falls as the cube of the spacing, so each rate step
 * cuts it by about 2.4). */
static const double RTOL_MAX = 1e-4, RTOL_STEP = 3.1622776601683795; /* 10^(1/2) */
static const double LIBVIV_RTOL_STEP = 1.7782794100389228;           /* 10^(1/4) */
static const double JOB_RTOL_MIN = 1e-9, ALONE_RTOL_MIN = 1e-12;
/* GSL's cheapest settings for the job use loose tolerances (its sampling
 * error dominates); tighter ones than this never paid in trials. */
static const double JOB_GSL_RTOL_MIN = 1e-8;
static const double RATE_MIN = 50, RATE_STEP = 1.333521432163324, RATE_MAX = 3000; /* 10^(1/8) */
/* No GSL setting is sampled faster than it takes to reach this error (the
 * tightest level reported): a faster rate only costs more. */
static const double JOB_ERR_FLOOR = 1e-8;
/* The tolerance of the integrators' overhead rows. */
static const double OVERHEAD_RTOL = 1e-8;
/* The error levels the tables report. */
static const double JOB_LEVELS[] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8};
static const double ALONE_LEVELS[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9};

/* One way of doing a table's work, and what it cost. */
typedef struct {
    int method;
    double rtol, rate; /* rate: GSL samples per second (job only) */
    double seconds, err;
    long nfev;
    int timed;  /* runs behind `seconds` */
    int always; /* re-timed with the candidates in any case */
} setting;

typedef struct {
    setting *items;
    int n, cap;
} setting_list;

static setting *list_add(setting_list *l, int method, double rtol, double rate)
{
    if (l->n == l->cap) {
        l->cap = l->cap ? 2 * l->cap : 64;
        l->items = realloc(l->items, (size_t)l->cap * sizeof *l->items);
        if (!l->items) {
            fprintf(stderr, "bench_integrate: out of memory\n");
            exit(1);
        }
    }
    setting *s = &l->items[l->n++];
    *s = (setting){.method = method, .rtol = rtol, .rate = rate};
    return s;
}

static void die(const char *what, int rc)
{
    fprintf(stderr, "bench_integrate: %s failed (%d)\n", what, rc);
    exit(1);
}

/* ------------------------------------------------------------- the job */

/* One pass of the job with one setting: ay_d at every U_r. */
typedef struct {
    setting *s;
    viv_response *r;
    viv_model *m;
    double ay[NUR];
    int rc;
} job_run;

static void run_job(void *arg)
{
    job_run *j = arg;
    const setting *s = j->s;
    long nfev = 0;
    j->rc = 0;
    for (int u = 0; u < NUR; u++) {
        if (s->method == LIBVIV) {
            double out[VIV_NMEASURES];
            long nf = 0;
            j->rc |= viv_model_set_ur(j->m, URS[u]);
            j->rc |= viv_response_compute(j->r, j->m, out, NULL);
            j->rc |= viv_response_get_nfev(j->r, &nf);
            j->ay[u] = out[VIV_AY_D];
            nfev += nf;
        } else {
            gslref_model p;
            gslref_result res;
            gslref_model_default(&p, URS[u]);
            const gslref_opts o = {gsl_type(s->method), s->rtol, s->rtol * ATOL_PER_RTOL,
                                   s->rate};
            j->rc |= gslref_response(&p, &o, T_END, WINDOW, &res);
            j->ay[u] = res.ay_d;
            nfev += res.nfev;
        }
    }
    j->s->nfev = nfev;
}

/* The largest relative error of ay over the U_r values. */
static double max_rel_error(const double *got, const double *ref, int n)
{
    double e = 0;
    for (int u = 0; u < n; u++)
        e = fmax(e, fabs(got[u] - ref[u]) / fabs(ref[u]));
    return e;
}

/* Time a job setting best-of-k (keeping the best over earlier calls). */
static void time_job(setting *s, int k, const void *ref)
{
    job_run j = {.s = s};
    if (viv_model_new(&j.m) || viv_response_new(&j.r) || viv_response_set_threads(j.r, 1) ||
        viv_response_set_tolerances(j.r, s->rtol, s->rtol * ATOL_PER_RTOL))
        die("libviv set-up", -1);
    double t = bench_best(k, run_job, &j);
    s->seconds = s->timed ? fmin(s->seconds, t) : t;
    s->timed += k;
    s->err = j.rc ? INFINITY : max_rel_error(j.ay, ref, NUR);
    viv_response_free(j.r);
    viv_model_free(j.m);
}

static void job_reference(double ref[NUR])
{
    setting s = {.method = RK8PD, .rtol = REF_RTOL, .rate = REF_RATE};
    job_run j = {.s = &s};
    run_job(&j);
    if (j.rc)
        die("the job's reference", j.rc);
    for (int u = 0; u < NUR; u++)
        ref[u] = j.ay[u];
}

/* The cheapest setting of a method whose error is at most level. */
static setting *cheapest(const setting_list *l, int method, double level)
{
    setting *best = NULL;
    for (int i = 0; i < l->n; i++) {
        setting *s = &l->items[i];
        if (s->method == method && s->err <= level && (!best || s->seconds < best->seconds))
            best = s;
    }
    return best;
}

/* Rate k is sampling-bound when the two previous tolerances gave the same
 * error there (within 10%) and that error still fell with the rate (by
 * half from rate k - 1): then it is the sampling's, not the integration's. */
static int sampling_bound(const double *prev, const double *prev2, int k)
{
    return k > 0 && isfinite(prev[k]) && fabs(prev[k] - prev2[k]) <= 0.1 * prev[k] &&
           prev[k] < 0.5 * prev[k - 1];
}

/* GSL at every tolerance, each at rising sampling rates, each timed once.
 * A tolerance's rates stop when sampling no longer pays: while sampling
 * dominates, three rate steps cut the error about 13-fold, and less than
 * 2-fold means the integration error dominates.  They also stop where a
 * looser-or-equal tolerance reached the tightest level: any setting with
 * a tighter tolerance and an equal or faster rate costs more.  At a
 * sampling-bound rate (sampling_bound) a tighter tolerance costs more for
 * the same error, so it is not run and the error is carried over. */
static void job_gsl_grid(setting_list *l, const void *ref)
{
    enum { LOOK_BACK = 3, MAX_RATES = 64 };
    for (int method = RKF45; method < NMETHOD; method++) {
        int cap = MAX_RATES; /* rates from here on cannot win */
        double err[MAX_RATES], prev[MAX_RATES], prev2[MAX_RATES];
        for (int k = 0; k < MAX_RATES; k++)
            err[k] = prev[k] = prev2[k] = INFINITY;
        for (double rtol = RTOL_MAX; rtol >= JOB_GSL_RTOL_MIN * 0.99; rtol /= RTOL_STEP) {
            double rate = RATE_MIN;
            for (int k = 0; k < cap && rate <= RATE_MAX; k++, rate *= RATE_STEP) {
                if (sampling_bound(prev, prev2, k)) {
                    err[k] = prev[k];
                } else {
                    setting *s = list_add(l, method, rtol, round(rate));
                    time_job(s, 1, ref);
                    err[k] = s->err;
                }
                if (err[k] <= JOB_ERR_FLOOR)
                    cap = k;
                if (err[k] <= JOB_ERR_FLOOR ||
                    (k >= LOOK_BACK && !(err[k] < 0.5 * err[k - LOOK_BACK]))) {
                    for (int rest = k + 1; rest < MAX_RATES; rest++)
                        err[rest] = INFINITY;
                    break;
                }
            }
            for (int k = 0; k < MAX_RATES; k++) {
                prev2[k] = prev[k];
                prev[k] = err[k];
            }
        }
    }
}

/* Re-time the settings that may be the cheapest of their method at some
 * level (within twice the cheapest by the first timing) in `rounds`
 * rounds, each candidate once per round, keeping each one's best: the
 * machine's changing load then hits every method alike. */
static void retime_candidates(setting_list *l, const double *levels, int nlevels, int rounds,
                              void (*time_fn)(setting *, int, const void *),
                              const void *ref)
{
    char *pick = calloc((size_t)l->n, 1);
    if (!pick)
        die("the candidates' allocation", -1);
    for (int i = 0; i < l->n; i++)
        pick[i] = (char)l->items[i].always;
    for (int method = 0; method < NMETHOD; method++)
        for (int e = 0; e < nlevels; e++) {
            const setting *best = cheapest(l, method, levels[e]);
            for (int i = 0; best && i < l->n; i++) {
                const setting *s = &l->items[i];
                if (s->method == method && s->err <= levels[e] &&
                    s->seconds <= 2 * best->seconds)
                    pick[i] = 1;
            }
        }
    for (int r = 0; r < rounds; r++)
        for (int i = 0; i < l->n; i++)
            if (pick[i])
                time_fn(&l->items[i], 1, ref);
    free(pick);
}

/* ---------------------------------------------------- the integrator alone */

typedef struct {
    setting *s;
    viv_integrator *ig;
    double final[NUR][GSLREF_N];
    int rc;
} alone_run;

static void run_alone(void *arg)
{
    alone_run *a = arg;
    const setting *s = a->s;
    long nfev = 0;
    a->rc = 0;
    for (int u = 0; u < NUR; u++) {
        gslref_model p;
        gslref_model_default(&p, URS[u]);
        double *y = a->final[u];
        gslref_initial_state(y);
        if (s->method == LIBVIV) {
            long nf = 0;
            a->rc |= viv_integrator_set_rhs(a->ig, gslref_rhs, &p);
            a->rc |= viv_integrator_reset(a->ig, 0.0, y);
            a->rc |= viv_integrator_evolve(a->ig, T_END);
            a->rc |= viv_integrator_get_state(a->ig, NULL, y);
            a->rc |= viv_integrator_get_stats(a->ig, &nf, NULL, NULL, NULL);
            nfev += nf;
        } else {
            const gslref_opts o = {gsl_type(s->method), s->rtol, s->rtol * ATOL_PER_RTOL, 0};
            p.nfev = 0;
            a->rc |= gslref_final(&p, &o, T_END, y);
            nfev += p.nfev;
        }
    }
    a->s->nfev = nfev;
}

/* The reference final states and, per component, the scale errors are
 * measured in: its largest magnitude along the reference trajectory. */
typedef struct {
    double final[NUR][GSLREF_N], scale[NUR][GSLREF_N];
} alone_ref;

static double state_error(const double (*y)[GSLREF_N], const alone_ref *ref)
{
    double e = 0;
    for (int u = 0; u < NUR; u++)
        for (int i = 0; i < GSLREF_N; i++)
            e = fmax(e, fabs(y[u][i] - ref->final[u][i]) / ref->scale[u][i]);
    return e;
}

static void time_alone(setting *s, int k, const void *ref)
{
    alone_run a = {.s = s};
    if (viv_integrator_new(&a.ig, GSLREF_N) ||
        viv_integrator_set_tolerances(a.ig, s->rtol, s->rtol * ATOL_PER_RTOL))
        die("libviv integrator set-up", -1);
    double t = bench_best(k, run_alone, &a);
    s->seconds = s->timed ? fmin(s->seconds, t) : t;
    s->timed += k;
    s->err = a.rc ? INFINITY : state_error((const double(*)[GSLREF_N])a.final, ref);
    viv_integrator_free(a.ig);
}

static void alone_reference(alone_ref *ref)
{
    enum { NT = 2001 };
    static double times[NT], states[NT * GSLREF_N];
    for (int k = 0; k < NT; k++)
        times[k] = T_END * k / (NT - 1);
    for (int u = 0; u < NUR; u++) {
        gslref_model p;
        gslref_model_default(&p, URS[u]);
        const gslref_opts o = {gsl_odeiv2_step_rk8pd, REF_RTOL, REF_RTOL * ATOL_PER_RTOL, 0};
        int rc = gslref_sample(&p, &o, times, NT, states);
        if (rc)
            die("the integrator's reference", rc);
        for (int i = 0; i < GSLREF_N; i++) {
            ref->final[u][i] = states[(NT - 1) * GSLREF_N + i];
            ref->scale[u][i] = 0;
            for (int k = 0; k < NT; k++)
                ref->scale[u][i] = fmax(ref->scale[u][i], fabs(states[k * GSLREF_N + i]));
        }
    }
}

/* --------------------------------------------------------------- output */

static void fmt(char *buf, size_t size, const char *f, double v)
{
    if (isfinite(v))
        snprintf(buf, size, f, v);
    else
        snprintf(buf, size, "-");
}

/* Per error level: the cheapest setting of each method that reaches it,
 * its cost, and the time ratio against libviv's. */
static void print_by_level(const char *caption, const setting_list *l, const double *levels,
                           int nlevels, int with_rate)
{
    static const bench_col cols[] = {{"error <=", 8}, {"method", -6}, {"rtol", 7},
                                     {"samples/s", 9}, {"achieved", 9}, {"seconds", 9},
                                     {"rhs evals", 10}, {"ratio", 6}};
    enum { NC = sizeof cols / sizeof *cols };
    bench_header(caption, cols, NC);
    for (int e = 0; e < nlevels; e++) {
        const setting *mine = cheapest(l, LIBVIV, levels[e]);
        for (int method = 0; method < NMETHOD; method++) {
            const setting *s = cheapest(l, method, levels[e]);
            char c[NC][32];
            const char *cells[NC];
            fmt(c[0], 32, "%.0e", method == 0 ? levels[e] : NAN);
            snprintf(c[1], 32, "%s", METHOD_NAME[method]);
            fmt(c[2], 32, "%.1e", s ? s->rtol : NAN);
            fmt(c[3], 32, "%.0f", s && with_rate && method != LIBVIV ? s->rate : NAN);
            fmt(c[4], 32, "%.1e", s ? s->err : NAN);
            fmt(c[5], 32, "%.4f", s ? s->seconds : NAN);
            fmt(c[6], 32, "%.0f", s ? (double)s->nfev : NAN);
            fmt(c[7], 32, "%.2f", s && mine ? s->seconds / mine->seconds : NAN);
            for (int k = 0; k < NC; k++)
                cells[k] = c[k];
            bench_row(cols, NC, cells);
        }
    }
}

/* The summary the issue asks for: libviv's time and its ratios. */
static void print_ratios(const char *caption, const setting_list *l, const double *levels,
                         int nlevels)
{
    static const bench_col cols[] = {{"error <=", 8}, {"libviv s", 9}, {"vs rkf45", 9},
                                     {"vs rkck", 9}, {"vs rk8pd", 9}, {"vs cheapest", 11}};
    enum { NC = sizeof cols / sizeof *cols };
    bench_header(caption, cols, NC);
    for (int e = 0; e < nlevels; e++) {
        const setting *mine = cheapest(l, LIBVIV, levels[e]);
        double low = INFINITY;
        char c[NC][32];
        const char *cells[NC];
        fmt(c[0], 32, "%.0e", levels[e]);
        fmt(c[1], 32, "%.4f", mine ? mine->seconds : NAN);
        for (int method = RKF45; method < NMETHOD; method++) {
            const setting *s = cheapest(l, method, levels[e]);
            double ratio = s && mine ? s->seconds / mine->seconds : NAN;
            fmt(c[1 + method], 32, "%.2f", ratio);
            if (s)
                low = fmin(low, s->seconds);
        }
        fmt(c[5], 32, "%.2f", mine ? low / mine->seconds : NAN);
        for (int k = 0; k < NC; k++)
            cells[k] = c[k];
        bench_row(cols, NC, cells);
    }
}

/* ------------------------------------------------------- rhs and overhead */

typedef struct {
    viv_rhs_fn f; /* called through a pointer, as the integrators do */
    gslref_model p;
    long calls;
    int dependent;
    double sink;
} rhs_run;

/* Independent calls can overlap in the processor; dependent ones wait
 * for the previous result, as Runge-Kutta stages do (each stage's input
 * is y + h * sum a_ij k_j). */
static void run_rhs(void *arg)
{
    rhs_run *r = arg;
    double y0[GSLREF_N], y[GSLREF_N], dy[GSLREF_N];
    gslref_initial_state(y0);
    y0[1] = 0.01;
    for (int i = 0; i < GSLREF_N; i++)
        y[i] = y0[i];
    for (long k = 0; k < r->calls; k++) {
        r->f(0.0, y, dy, &r->p);
        if (r->dependent)
            for (int i = 0; i < GSLREF_N; i++)
                y[i] = y0[i] + 1e-9 * dy[i];
        else
            r->sink += dy[7];
    }
    r->sink += y[0];
}

static double rhs_cost(int dependent)
{
    rhs_run r = {.f = gslref_rhs, .calls = 2000000, .dependent = dependent};
    gslref_model_default(&r.p, 6.4);
    return bench_best(10, run_rhs, &r) / (double)r.calls;
}

/* The integrators' own cost per evaluation at rtol 1e-8 (alone): total
 * time less the evaluations' (dependent calls), per evaluation. */
static void print_overhead(const setting_list *alone, const setting *job_pick, double t_dep)
{
    static const bench_col cols[] = {{"integrator", -28}, {"rhs evals", 10}, {"seconds", 9},
                                     {"ns/eval", 8}, {"own ns/eval", 11}};
    enum { NC = sizeof cols / sizeof *cols };
    bench_header("Own cost per rhs evaluation (total time minus rhs time, per evaluation)", cols,
                 NC);
    for (int i = 0; i <= alone->n; i++) {
        const setting *s = i < alone->n ? &alone->items[i] : job_pick;
        if (!s || (i < alone->n && fabs(s->rtol / OVERHEAD_RTOL - 1) > 1e-6))
            continue;
        char c[NC][40];
        const char *cells[NC];
        if (i < alone->n)
            snprintf(c[0], 40, "%s, alone, rtol 1e-8", METHOD_NAME[s->method]);
        else
            snprintf(c[0], 40, "libviv, job at 1e-6 (rtol %.0e)", s->rtol);
        snprintf(c[1], 40, "%ld", s->nfev);
        snprintf(c[2], 40, "%.4f", s->seconds);
        snprintf(c[3], 40, "%.1f", 1e9 * s->seconds / (double)s->nfev);
        snprintf(c[4], 40, "%.1f", 1e9 * (s->seconds / (double)s->nfev - t_dep));
        for (int k = 0; k < NC; k++)
            cells[k] = c[k];
        bench_row(cols, NC, cells);
    }
}

/* ----------------------------------------------------------------- main */

#define NLEVELS(a) ((int)(sizeof a / sizeof *a))

/* Table 1: libviv at every tolerance, the GSL grid, the candidates
 * re-timed in rounds. */
static void job_table(setting_list *job)
{
    double t0 = bench_now(), ref[NUR];
    job_reference(ref);
    for (double rtol = RTOL_MAX; rtol >= JOB_RTOL_MIN * 0.99; rtol /= LIBVIV_RTOL_STEP)
        time_job(list_add(job, LIBVIV, rtol, 0), 1, ref);
    setting check = {.method = LIBVIV, .rtol = REF_RTOL};
    time_job(&check, 1, ref);
    printf("\nJob reference: GSL rk8pd rtol %.0e, %.0f samples/s; libviv at rtol %.0e differs "
           "by %.1e\n",
           REF_RTOL, REF_RATE, REF_RTOL, check.err);
    job_gsl_grid(job, ref);
    retime_candidates(job, JOB_LEVELS, NLEVELS(JOB_LEVELS), 3, time_job, ref);
    print_by_level("Table 1, the job: ay_d of the 200 s run at 5 U_r, cheapest setting per "
                   "method reaching each error",
                   job, JOB_LEVELS, NLEVELS(JOB_LEVELS), 1);
    print_ratios("Table 1 summary (the job): time ratios, GSL / libviv", job, JOB_LEVELS,
                 NLEVELS(JOB_LEVELS));
    printf("(%d settings tried, %.0f s)\n", job->n, bench_now() - t0);
}

/* Table 2: every method at every tolerance, the candidates and the
 * overhead rows re-timed in rounds. */
static void alone_table(setting_list *alone)
{
    double t0 = bench_now();
    alone_ref aref;
    alone_reference(&aref);
    for (int method = 0; method < NMETHOD; method++)
        for (double rtol = RTOL_MAX; rtol >= ALONE_RTOL_MIN * 0.99;
             rtol /= method == LIBVIV ? LIBVIV_RTOL_STEP : RTOL_STEP) {
            setting *s = list_add(alone, method, rtol, 0);
            time_alone(s, 1, &aref);
            s->always = fabs(rtol / OVERHEAD_RTOL - 1) < 1e-6; /* an overhead row */
        }
    retime_candidates(alone, ALONE_LEVELS, NLEVELS(ALONE_LEVELS), 3, time_alone, &aref);
    setting check = {.method = LIBVIV, .rtol = REF_RTOL};
    time_alone(&check, 1, &aref);
    printf("\nIntegrator reference: GSL rk8pd rtol %.0e; libviv at rtol %.0e differs by %.1e "
           "(max over components, relative to each one's largest magnitude)\n",
           REF_RTOL, REF_RTOL, check.err);
    print_by_level("Table 2, the integrator alone: 0 -> 200 s, no output, final-state error",
                   alone, ALONE_LEVELS, NLEVELS(ALONE_LEVELS), 0);
    print_ratios("Table 2 summary (the integrator alone): time ratios, GSL / libviv", alone,
                 ALONE_LEVELS, NLEVELS(ALONE_LEVELS));
    printf("(%d settings tried, %.0f s)\n", alone->n, bench_now() - t0);
}

int main(void)
{
    gsl_set_error_handler_off();
    setvbuf(stdout, NULL, _IOLBF, 0); /* each table as soon as it is done */
    double t_start = bench_now();
    printf("bench_integrate: libviv DOPRI5 against GSL rkf45, rkck, rk8pd; VIV model,\n"
           "U_r = 3, 5, 6.4, 7, 10; 0 -> %.0f s; single-threaded; atol = %.0e rtol.\n"
           "ratio = GSL seconds / libviv seconds at the same achieved error (> 1: libviv "
           "faster).\nseconds: CPU time of the (single) thread, best of the runs.\n",
           T_END, ATOL_PER_RTOL);
    setting_list job = {0}, alone = {0};
    job_table(&job);
    alone_table(&alone);
    double t_ind = rhs_cost(0), t_dep = rhs_cost(1);
    printf("\nOne rhs evaluation (gslref_rhs, through a pointer, as the integrators call it): "
           "%.1f ns independent, %.1f ns dependent (each call's input from the previous "
           "output)\n",
           1e9 * t_ind, 1e9 * t_dep);
    print_overhead(&alone, cheapest(&job, LIBVIV, 1e-6), t_dep);
    printf("\nbench_integrate: %.0f s\n", bench_now() - t_start);
    free(job.items);
    free(alone.items);
    return 0;
}

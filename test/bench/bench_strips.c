/* make bench: viv_strips against the same work written by a host over
 * today's calls (one viv_integrator per strip over viv_model_wake_rhs()),
 * side by side in the same run (docs/strips.md, "How fast").
 *
 * The case: D 28 mm, U 0.95 m/s (the Delta Flume riser's fastest
 * current), host dt 1 ms, the seed's wake parameters, acceleration
 * coupling.  Every strip is driven by a prescribed motion near lock-in:
 * cross-flow y = AY sin(2 pi F t + phi), in-line x = AX sin(4 pi F t + 2 phi)
 * (the figure-eight of a locked-in cylinder), AY = 0.5 D, AX = 0.1 D,
 * F = 6.2 Hz against the shedding frequency St U / D = 6.45 Hz; strip i
 * has the phase phi = 2 pi (i mod 64) / 64.  The axis is z, the flow x.
 *
 *  1. Accuracy: the force of a few strips over 10 s against a tight
 *     reference (the strips at 20000 sub-steps per shedding period; checked
 *     against the integrator at rtol 1e-12).  Both paths integrate the same
 *     problem: the wake driven by the motion interpolated between the host's
 *     steps (acceleration linear in each step).  The integrator's tolerance
 *     is searched from 1e-3 to 1e-11.  Its step is at most the host's (the
 *     motion beyond t + dt is not known yet), so its error cannot exceed
 *     that of one DOPRI5 step per host step, whatever the tolerance: its
 *     loosest tolerance is its cheapest, and the one it is timed at.  The
 *     strips at their default sub-steps are compared with it: equal
 *     accuracy when their error is at most the integrator's there.  Only
 *     if it is not are the strips' sub-steps raised until it is (a further
 *     row, "tighter strips").
 *  2. Cost per strip per host step, at 1e4 and 1e6 strips, 1 and 2
 *     threads, and of the host-written path at the matched tolerance.  Only
 *     the library's calls are timed, not the filling of the host's arrays.
 *     One thread: the thread's CPU time (bench_cpu), the three paths
 *     interleaved step by step so that the machine's load hits them alike;
 *     two threads: wall time (bench_now), the only clock that sees both.
 *     Best of several runs, and the fastest single step.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "benchutil.h"
#include "viv.h"

static const double PI = 3.14159265358979323846;
static const double D = 0.028, U = 0.95, DT = 1e-3;
static const double AY_D = 0.5, AX_D = 0.1, F_HZ = 6.2;
enum { NPHASE = 64 };

/* Accuracy runs: strips, length. */
enum { NACC = 4 };
static const double T_ACC = 10.0;
static const int REF_SUBSTEPS = 20000;
/* Timing runs: two threads best of K_STRIPS; the one-thread paths,
 * interleaved, best of K_HOST (slower to set up: an integrator per strip). */
enum { K_STRIPS = 5, K_HOST = 3 };

static void die(const char *what, int rc)
{
    fprintf(stderr, "bench_strips: %s failed (%d): %s\n", what, rc, viv_last_errmsg());
    exit(1);
}

static void *xcalloc(size_t n, size_t size)
{
    void *p = calloc(n, size);
    if (!p) {
        fprintf(stderr, "bench_strips: out of memory (%zu x %zu bytes)\n", n, size);
        exit(1);
    }
    return p;
}

/* ------------------------------------------------------------- the host */

/* The host's arrays of n strips (3 n doubles each). */
typedef struct {
    size_t n;
    double *axis, *flow, *x, *v, *a, *force;
} host;

static void host_init(host *h, size_t n)
{
    h->n = n;
    h->axis = xcalloc(3 * n, sizeof(double));
    h->flow = xcalloc(3 * n, sizeof(double));
    h->x = xcalloc(3 * n, sizeof(double));
    h->v = xcalloc(3 * n, sizeof(double));
    h->a = xcalloc(3 * n, sizeof(double));
    h->force = xcalloc(3 * n, sizeof(double));
    for (size_t i = 0; i < n; i++) {
        h->axis[3 * i + 2] = 1;
        h->flow[3 * i] = U;
    }
}

static void host_free(host *h)
{
    free(h->axis);
    free(h->flow);
    free(h->x);
    free(h->v);
    free(h->a);
    free(h->force);
}

/* The prescribed motion of every strip at time t. */
static void host_motion(host *h, double t)
{
    double m[NPHASE][6];
    double w = 2 * PI * F_HZ, ay = AY_D * D, ax = AX_D * D;
    for (int k = 0; k < NPHASE; k++) {
        double ph = 2 * PI * k / NPHASE;
        double sy = sin(w * t + ph), cy = cos(w * t + ph);
        double sx = sin(2 * w * t + 2 * ph), cx = cos(2 * w * t + 2 * ph);
        m[k][0] = ax * sx;
        m[k][1] = 2 * w * ax * cx;
        m[k][2] = -4 * w * w * ax * sx;
        m[k][3] = ay * sy;
        m[k][4] = w * ay * cy;
        m[k][5] = -w * w * ay * sy;
    }
    for (size_t i = 0; i < h->n; i++) {
        const double *p = m[i % NPHASE];
        h->x[3 * i] = p[0];
        h->v[3 * i] = p[1];
        h->a[3 * i] = p[2];
        h->x[3 * i + 1] = p[3];
        h->v[3 * i + 1] = p[4];
        h->a[3 * i + 1] = p[5];
    }
}

static void model_make(viv_model **m)
{
    int rc = viv_model_new(m);
    if (!rc)
        rc = viv_model_set(*m, "D", D);
    if (!rc)
        rc = viv_model_set_flow_speed(*m, U);
    if (rc)
        die("the model", rc);
}

/* ----------------------------------------------------------- the strips */

static viv_strips *strips_make(const viv_model *m, size_t n, int threads, int substeps,
                               host *h)
{
    viv_strips *s = NULL;
    int rc = viv_strips_new(&s, n, m);
    if (!rc)
        rc = viv_strips_set_threads(s, threads);
    if (!rc && substeps)
        rc = viv_strips_set_substeps(s, substeps);
    host_motion(h, 0);
    if (!rc)
        rc = viv_strips_start(s, 0, n, h->axis, h->flow, h->x, h->v, h->a, h->force);
    if (rc)
        die("the strips' set-up", rc);
    return s;
}

/* ------------------------------------------- the host-written path today */

/* What the host keeps per strip: its integrator, the local motion at both
 * ends of the current step, and the model (shared, const). */
typedef struct {
    const viv_model *m;
    viv_integrator *ig;
    double t0, dt;
    double d0[2], d1[2], v0[2], v1[2], a0[2], a1[2];
} hstrip;

/* The wake's right-hand side with the motion interpolated in the step as
 * the strips do it: acceleration linear (the coupling reads only it);
 * velocity and displacement linear too, since viv_model_wake_rhs wants
 * all six values finite. */
static int hstrip_rhs(double t, const double *y, double *dy, void *user)
{
    const hstrip *p = user;
    double th = (t - p->t0) / p->dt;
    double mo[6];
    for (int c = 0; c < 2; c++) {
        mo[3 * c] = p->d0[c] + th * (p->d1[c] - p->d0[c]);
        mo[3 * c + 1] = p->v0[c] + th * (p->v1[c] - p->v0[c]);
        mo[3 * c + 2] = p->a0[c] + th * (p->a1[c] - p->a0[c]);
    }
    return viv_model_wake_rhs(p->m, y, mo, dy) ? -1 : 0;
}

typedef struct {
    size_t n;
    hstrip *st;
} hpath;

static void hpath_init(hpath *hp, const viv_model *m, size_t n, double rtol, host *h)
{
    double s0[VIV_MODEL_NSTATE];
    if (viv_model_get_initial_state(m, s0))
        die("the model's initial state", -1);
    hp->n = n;
    hp->st = xcalloc(n, sizeof *hp->st);
    host_motion(h, 0);
    for (size_t i = 0; i < n; i++) {
        hstrip *p = &hp->st[i];
        p->m = m;
        /* the frame is x in-line, y cross-flow: see hpath_step */
        for (int c = 0; c < 2; c++) {
            p->d0[c] = p->d1[c] = h->x[3 * i + c];
            p->v0[c] = p->v1[c] = h->v[3 * i + c];
            p->a0[c] = p->a1[c] = h->a[3 * i + c];
        }
        p->t0 = 0;
        p->dt = DT;
        int rc = viv_integrator_new(&p->ig, 4);
        if (!rc)
            rc = viv_integrator_set_rhs(p->ig, hstrip_rhs, p);
        if (!rc)
            rc = viv_integrator_set_tolerances(p->ig, rtol, rtol);
        if (!rc)
            rc = viv_integrator_reset(p->ig, 0.0, s0 + 4);
        if (rc)
            die("an integrator's set-up", rc);
    }
}

static void hpath_free(hpath *hp)
{
    for (size_t i = 0; i < hp->n; i++)
        viv_integrator_free(hp->st[i].ig);
    free(hp->st);
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* One host step of every strip from t to t + dt, as a host writes it
 * today: its own frame (axis, flow's normal component, in-line and
 * cross-flow directions), the local motion, the integrator to t + dt,
 * the force at the end and its rotation back to global axes. */
static int hpath_step(hpath *hp, const host *h, double t, double dt)
{
    int rc = 0;
    for (size_t i = 0; i < hp->n && !rc; i++) {
        hstrip *p = &hp->st[i];
        const double *ax = h->axis + 3 * i, *fl = h->flow + 3 * i;
        double inv = 1 / sqrt(dot3(ax, ax)), tt[3] = {ax[0] * inv, ax[1] * inv, ax[2] * inv};
        double al = dot3(fl, tt), un[3] = {fl[0] - al * tt[0], fl[1] - al * tt[1],
                                           fl[2] - al * tt[2]};
        double iu = 1 / sqrt(dot3(un, un)), e1[3] = {un[0] * iu, un[1] * iu, un[2] * iu};
        double e2[3] = {tt[1] * e1[2] - tt[2] * e1[1], tt[2] * e1[0] - tt[0] * e1[2],
                        tt[0] * e1[1] - tt[1] * e1[0]};
        memcpy(p->d0, p->d1, sizeof p->d0);
        memcpy(p->v0, p->v1, sizeof p->v0);
        memcpy(p->a0, p->a1, sizeof p->a0);
        const double *e[2] = {e1, e2};
        for (int c = 0; c < 2; c++) {
            p->d1[c] = dot3(h->x + 3 * i, e[c]);
            p->v1[c] = dot3(h->v + 3 * i, e[c]);
            p->a1[c] = dot3(h->a + 3 * i, e[c]);
        }
        p->t0 = t;
        p->dt = dt;
        double y[4], out[4];
        rc = viv_integrator_evolve(p->ig, t + dt);
        if (!rc)
            rc = viv_integrator_get_state(p->ig, NULL, y);
        if (!rc)
            rc = viv_model_fluid_force(p->m, p->v1[0], p->v1[1], y[0], y[2], out);
        double *F = h->force + 3 * i;
        for (int k = 0; k < 3; k++)
            F[k] = out[2] * e1[k] + out[3] * e2[k];
    }
    return rc;
}

static long hpath_nfev(const hpath *hp)
{
    long total = 0;
    for (size_t i = 0; i < hp->n; i++) {
        long nf = 0;
        viv_integrator_get_stats(hp->st[i].ig, &nf, NULL, NULL, NULL);
        total += nf;
    }
    return total;
}

/* ------------------------------------------------------------- accuracy */

enum { NACC_STEPS = 10000 }; /* T_ACC / DT */

/* The force history of NACC strips over T_ACC: the strips with the given
 * sub-steps per period (0: the default), or the host path at rtol (> 0). */
static void history(const viv_model *m, int substeps, double rtol, double *F, long *work)
{
    host h;
    host_init(&h, NACC);
    viv_strips *s = NULL;
    hpath hp = {0, NULL};
    if (rtol > 0)
        hpath_init(&hp, m, NACC, rtol, &h);
    else
        s = strips_make(m, NACC, 1, substeps, &h);
    long sub = 0;
    for (int k = 0; k < NACC_STEPS; k++) {
        double t = k * DT;
        host_motion(&h, t + DT);
        int rc;
        if (s) {
            long tot = 0;
            rc = viv_strips_step(s, DT, NACC, h.axis, h.flow, h.x, h.v, h.a, h.force);
            viv_strips_get_substeps(s, NULL, &tot);
            sub += tot;
        } else {
            rc = hpath_step(&hp, &h, t, DT);
        }
        if (rc)
            die(s ? "viv_strips_step" : "the host path", rc);
        memcpy(F + (size_t)k * 3 * NACC, h.force, 3 * NACC * sizeof(double));
    }
    *work = s ? sub : hpath_nfev(&hp);
    viv_strips_free(s);
    if (rtol > 0)
        hpath_free(&hp);
    host_free(&h);
}

/* The largest |F - F_ref| over the run and the strips, over the largest |F_ref|. */
static double force_error(const double *F, const double *ref)
{
    double e = 0, big = 0;
    for (size_t k = 0; k < (size_t)NACC_STEPS * NACC; k++) {
        const double *f = F + 3 * k, *r = ref + 3 * k;
        double d[3] = {f[0] - r[0], f[1] - r[1], f[2] - r[2]};
        e = fmax(e, sqrt(dot3(d, d)));
        big = fmax(big, sqrt(dot3(r, r)));
    }
    return e / big;
}

/* ----------------------------------------------------------------- cost */

/* Seconds per run of `steps` host steps, best of the runs: CPU time of
 * the thread with one thread, wall time with more. */
typedef struct {
    double sec, wall, proc; /* proc: CPU time of all threads */
    double step_wall;       /* the fastest single step, wall time */
    long sub_max, sub_total;
} cost;

/* CPU seconds of the whole process, every thread's: with two threads,
 * the work they did, without the time one waited for a core. */
static double proc_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static cost strips_cost(const viv_model *m, size_t n, int threads, int substeps, int steps)
{
    host h;
    host_init(&h, n);
    cost c = {1e300, 1e300, 1e300, 1e300, 0, 0};
    for (int r = 0; r < K_STRIPS; r++) {
        viv_strips *s = strips_make(m, n, threads, substeps, &h);
        double sec = 0, wall = 0, proc = 0;
        for (int k = 0; k < steps; k++) {
            host_motion(&h, (k + 1) * DT);
            double c0 = bench_cpu(), w0 = bench_now(), p0 = proc_cpu();
            int rc = viv_strips_step(s, DT, n, h.axis, h.flow, h.x, h.v, h.a, h.force);
            double w1 = bench_now();
            sec += bench_cpu() - c0;
            wall += w1 - w0;
            proc += proc_cpu() - p0;
            c.step_wall = fmin(c.step_wall, w1 - w0);
            if (rc)
                die("viv_strips_step", rc);
        }
        viv_strips_get_substeps(s, &c.sub_max, &c.sub_total);
        viv_strips_free(s);
        c.sec = fmin(c.sec, threads > 1 ? wall : sec);
        c.wall = fmin(c.wall, wall);
        c.proc = fmin(c.proc, proc);
    }
    host_free(&h);
    return c;
}

/* The three single-threaded paths interleaved step by step, best of
 * `rounds`: the strips at the default sub-steps (P_STRIPS), the host path
 * at rtol (P_HOST), the strips at tight_n sub-steps per period (P_TIGHT,
 * skipped when 0).  Interleaved, the machine's changing load hits all three
 * alike (as in bench_integrate). */
enum { P_STRIPS, P_HOST, P_TIGHT, NPATH };

static void interleaved_cost(const viv_model *m, size_t n, double rtol, int tight_n, int steps,
                             int rounds, cost out[NPATH], long *nfev)
{
    host h;
    host_init(&h, n);
    for (int p = 0; p < NPATH; p++)
        out[p] = (cost){1e300, 1e300, 1e300, 1e300, 0, 0};
    for (int r = 0; r < rounds; r++) {
        viv_strips *st[NPATH] = {strips_make(m, n, 1, 0, &h), NULL,
                                 tight_n ? strips_make(m, n, 1, tight_n, &h) : NULL};
        hpath hp = {0, NULL};
        hpath_init(&hp, m, n, rtol, &h);
        double sec[NPATH] = {0}, wall[NPATH] = {0}, proc[NPATH] = {0};
        long nf0 = hpath_nfev(&hp);
        for (int k = 0; k < steps; k++) {
            host_motion(&h, (k + 1) * DT);
            for (int p = 0; p < NPATH; p++) {
                if (p != P_HOST && !st[p])
                    continue;
                double c0 = bench_cpu(), w0 = bench_now(), p0 = proc_cpu();
                int rc = p == P_HOST ? hpath_step(&hp, &h, k * DT, DT)
                                     : viv_strips_step(st[p], DT, n, h.axis, h.flow, h.x, h.v,
                                                       h.a, h.force);
                double w1 = bench_now();
                sec[p] += bench_cpu() - c0;
                wall[p] += w1 - w0;
                proc[p] += proc_cpu() - p0;
                out[p].step_wall = fmin(out[p].step_wall, w1 - w0);
                if (rc)
                    die(p == P_HOST ? "the host path" : "viv_strips_step", rc);
            }
        }
        *nfev = hpath_nfev(&hp) - nf0;
        for (int p = 0; p < NPATH; p++) {
            if (st[p])
                viv_strips_get_substeps(st[p], &out[p].sub_max, &out[p].sub_total);
            viv_strips_free(st[p]);
            out[p].sec = fmin(out[p].sec, sec[p]);
            out[p].wall = fmin(out[p].wall, wall[p]);
            out[p].proc = fmin(out[p].proc, proc[p]);
        }
        hpath_free(&hp);
    }
    host_free(&h);
}

static double load1(void)
{
    double l = NAN;
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (fscanf(f, "%lf", &l) != 1)
            l = NAN;
        fclose(f);
    }
    return l;
}

/* ----------------------------------------------------------------- main */

/* The integrator's tolerances searched: 1e-3 down to 1e-11, two per decade. */
static const double RTOL_MAX = 1e-3, RTOL_MIN = 1e-11, RTOL_STEP = 3.1622776601683795;
enum { MAXTOL = 40 };

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    double t_start = bench_now();
    viv_model *m = NULL;
    model_make(&m);
    double om = 0;
    viv_model_derived(m, "OmegaF", &om);
    printf("bench_strips: viv_strips against one viv_integrator per strip over "
           "viv_model_wake_rhs().\nD = %.3f m, U = %.2f m/s, host dt = %.0e s; shedding %.3f Hz "
           "(period %.4f s); seed wake parameters, acceleration coupling.\n"
           "Motion: y = %.2f D sin(2 pi %.1f Hz t + phi), x = %.2f D sin(2 pi %.1f Hz t + 2 phi), "
           "64 phases along the line.\nLoad average (1 min) at the start: %.2f on 2 cores.\n",
           D, U, DT, om / (2 * PI), 2 * PI / om, AY_D, F_HZ, AX_D, 2 * F_HZ, load1());

    /* 1. accuracy */
    size_t hsize = (size_t)NACC_STEPS * 3 * NACC;
    double *ref = xcalloc(hsize, sizeof(double)), *F = xcalloc(hsize, sizeof(double));
    double *ref2 = xcalloc(hsize, sizeof(double));
    long work;
    history(m, REF_SUBSTEPS, 0, ref, &work);
    history(m, 0, 1e-12, ref2, &work);
    double ref_diff = force_error(ref2, ref);
    history(m, 0, 0, F, &work);
    double strips_err = force_error(F, ref);
    double strips_sub = (double)work / ((double)NACC_STEPS * NACC);
    printf("\nReference: the strips at %d sub-steps per shedding period; the integrator at "
           "rtol 1e-12 differs from it by %.1e.\nForce error = max over %d strips and %.0f s of "
           "|F - F_ref|, over max |F_ref|.\n",
           REF_SUBSTEPS, ref_diff, NACC, T_ACC);

    static const bench_col tcols[] = {{"path", -22}, {"rtol", 7}, {"force error", 11},
                                      {"rhs/step", 8}};
    enum { NTC = sizeof tcols / sizeof *tcols };
    bench_header("Accuracy: the integrator's tolerance searched for the strips' error", tcols,
                 NTC);
    char c[10][48];
    const char *cells[10];
    for (int k = 0; k < 10; k++)
        cells[k] = c[k];
    snprintf(c[0], 48, "strips (default)");
    snprintf(c[1], 48, "-");
    snprintf(c[2], 48, "%.2e", strips_err);
    snprintf(c[3], 48, "%.0f", 6 * strips_sub);
    bench_row(tcols, NTC, cells);
    double tol_err[MAXTOL], tols[MAXTOL];
    int ntol = 0;
    for (double rtol = RTOL_MAX; rtol >= RTOL_MIN * 0.99 && ntol < MAXTOL; rtol /= RTOL_STEP) {
        history(m, 0, rtol, F, &work);
        tols[ntol] = rtol;
        tol_err[ntol] = force_error(F, ref);
        snprintf(c[0], 48, "integrator");
        snprintf(c[1], 48, "%.1e", rtol);
        snprintf(c[2], 48, "%.2e", tol_err[ntol]);
        snprintf(c[3], 48, "%.2f", (double)work / ((double)NACC_STEPS * NACC));
        bench_row(tcols, NTC, cells);
        ntol++;
    }
    /* The integrator at its loosest tolerance, its cheapest: its step is
     * at most the host's (the host knows the motion only up to the end of
     * its step), so no tolerance makes it less accurate than one DOPRI5
     * step per host step.  Equal accuracy: the strips' error at most its. */
    double pick_rtol = tols[0], pick_err = tol_err[0];
    int equal = strips_err <= pick_err;
    printf("The integrator at its loosest tolerance, rtol = atol = %.1e: error %.4e; the strips "
           "(default): %.4e, %s.\n",
           pick_rtol, pick_err, strips_err,
           equal ? "at least as accurate" : "less accurate: their sub-steps are raised below");

    /* Only if the default strips are less accurate: their sub-steps per
     * period raised until their error is at most the integrator's. */
    int tight_n = 0;
    double tight_err = NAN, tight_sub = NAN;
    for (int msub = 2; msub <= 32 && !tight_n && !equal; msub++) {
        /* the most sub-steps per period that give msub per host step */
        int nsub = (int)floor(msub * 2 * PI / (DT * om) * (1 - 1e-9));
        history(m, nsub, 0, F, &work);
        double e = force_error(F, ref);
        snprintf(c[0], 48, "strips, %d/period", nsub);
        snprintf(c[1], 48, "-");
        snprintf(c[2], 48, "%.2e", e);
        snprintf(c[3], 48, "%.0f", 6.0 * (double)work / ((double)NACC_STEPS * NACC));
        bench_row(tcols, NTC, cells);
        if (e <= pick_err) {
            tight_n = nsub;
            tight_err = e;
            tight_sub = (double)work / ((double)NACC_STEPS * NACC);
        }
    }
    if (tight_n)
        printf("At the integrator's error: the strips at %d sub-steps per period (%.0f per host "
               "step), error %.2e.\n",
               tight_n, tight_sub, tight_err);

    /* 2. cost */
    static const bench_col cols[] = {{"path", -27}, {"strips", 7}, {"thr", 3},
                                     {"clock", 5}, {"ns/strip-step", 13}, {"cpu ns", 6},
                                     {"substeps", 8}, {"force error", 11}, {"ratio", 6}};
    enum { NC = sizeof cols / sizeof *cols };
    const size_t sizes[2] = {10000, 1000000};
    const int steps[2] = {1000, 20};
    printf("\nLoad average (1 min) before the timing: %.2f on 2 cores.\n", load1());
    bench_header("Cost per strip per host step.  One thread: the strips, the host path and the "
                 "tighter strips\ninterleaved step by step, best of 3 runs; two threads: best of "
                 "5 runs.  clock: cpu = the thread's\nCPU time, wall = elapsed; best step = the "
                 "fastest single host step (wall); cpu ns = CPU time\nof all threads; ratio = "
                 "host path / strips (1 thread), at the accuracy of the row",
                 cols, NC);
    for (int z = 0; z < 2; z++) {
        double per = 1e9 / ((double)sizes[z] * steps[z]);
        cost pc[NPATH], two;
        long nfev = 0;
        interleaved_cost(m, sizes[z], pick_rtol, tight_n, steps[z], K_HOST, pc, &nfev);
        two = strips_cost(m, sizes[z], 2, 0, steps[z]);
        const cost *rows[5] = {&pc[P_STRIPS], &pc[P_STRIPS], &two, &pc[P_HOST], &pc[P_TIGHT]};
        for (int row = 0; row < 5; row++) {
            const cost *q = rows[row];
            int th = row == 2 ? 2 : 1;
            int host_row = row == 3, tight_row = row == 4;
            if (tight_row && !tight_n)
                continue;
            if (host_row)
                snprintf(c[0], 48, "integrator, rtol %.0e", pick_rtol);
            else if (tight_row)
                snprintf(c[0], 48, "viv_strips_step, %d/per", tight_n);
            else
                snprintf(c[0], 48, "viv_strips_step");
            snprintf(c[1], 48, "%zu", sizes[z]);
            snprintf(c[2], 48, "%d", th);
            snprintf(c[3], 48, "%s", row == 0 || host_row || tight_row ? "cpu" : "wall");
            snprintf(c[4], 48, "%.1f", per * (row == 1 ? q->wall : q->sec));
            snprintf(c[5], 48, "%.1f", per * q->proc);
            if (host_row)
                snprintf(c[6], 48, "%.2f", (double)nfev / ((double)sizes[z] * steps[z]) / 6.0);
            else
                snprintf(c[6], 48, "%ld", q->sub_max);
            snprintf(c[7], 48, "%.2e", host_row ? pick_err : tight_row ? tight_err : strips_err);
            if (host_row)
                snprintf(c[8], 48, "%.2f", pc[P_HOST].sec / pc[P_STRIPS].sec);
            else if (tight_row)
                snprintf(c[8], 48, "%.2f", pc[P_HOST].sec / pc[P_TIGHT].sec);
            else
                snprintf(c[8], 48, "-");
            bench_row(cols, NC, cells);
            if (row == 1 || row == 2) { /* the fastest single step */
                snprintf(c[0], 48, "viv_strips_step, best step");
                snprintf(c[4], 48, "%.1f", 1e9 * q->step_wall / (double)sizes[z]);
                snprintf(c[5], 48, "-");
                bench_row(cols, NC, cells);
            }
        }
    }
    printf("(substeps: fifth-order Runge-Kutta sub-steps (6 stages) per host step of the "
           "strips (viv_strips_get_substeps,\nthe largest over the strips); for the "
           "integrator, DOPRI5 steps per host step (rhs evaluations / 6).)\n"
           "Goals: <= 150 ns per strip-step on one thread (aim 100); host path / strips >= 3 "
           "at equal accuracy.\nLoad average (1 min) at the end: %.2f on 2 cores.\n"
           "bench_strips: %.0f s\n",
           load1(), bench_now() - t_start);
    free(ref);
    free(ref2);
    free(F);
    viv_model_free(m);
    return 0;
}

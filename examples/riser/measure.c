/*
 * Measures of the riser host (measure.h).  Statistics are sums over the
 * samples of the window (one per host step), so that they cost nothing
 * per step beyond a pass over the nodes; the modal coordinates are kept
 * whole so that the frequency of whichever mode dominates can be counted
 * afterwards.  Definitions are in docs/riser.md.
 */
#include "measure.h"

#include "fe.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

static double *alloc(long n, double fill)
{
    double *p = malloc((size_t)(n > 0 ? n : 1) * sizeof *p);
    if (p)
        for (long i = 0; i < n; i++)
            p[i] = fill;
    return p;
}

int riser_measure_new(struct riser_measure *m, int nnode, double length, int nmodes, long cap,
                      double st_from, long st_stride, long st_cap)
{
    int n = nnode;
    m->nnode = n;
    m->nmodes = nmodes;
    m->length = length;
    m->count = 0;
    m->cap = cap;
    m->sum_x = alloc(n, 0.0);
    m->sum_x2 = alloc(n, 0.0);
    m->sum_y = alloc(n, 0.0);
    m->sum_y2 = alloc(n, 0.0);
    m->min_y = alloc(n, DBL_MAX);
    m->max_y = alloc(n, -DBL_MAX);
    m->basis = alloc((long)nmodes * n, 0.0);
    m->t = alloc(cap, 0.0);
    m->q = alloc((long)nmodes * cap, 0.0);
    m->st_from = st_from;
    m->st_stride = st_stride > 0 ? st_stride : 1;
    m->st_count = 0;
    m->st_cap = st_cap;
    m->st_t = alloc(st_cap, 0.0);
    m->st_y = alloc(st_cap * n, 0.0);
    if (!m->sum_x || !m->sum_x2 || !m->sum_y || !m->sum_y2 || !m->min_y || !m->max_y ||
        !m->basis || !m->t || !m->q || !m->st_t || !m->st_y) {
        riser_measure_free(m);
        return -1;
    }
    /* q_n = (2/L) int y sin(n pi z/L) dz by the trapezoid rule on the nodes: the modal
     * amplitude of y = sum q_n sin(n pi z/L). */
    double h = length / (n - 1);
    for (int k = 0; k < nmodes; k++)
        for (int i = 0; i < n; i++) {
            double w = (i == 0 || i == n - 1) ? 0.5 * h : h;
            m->basis[(long)k * n + i] = 2.0 / length * w * sin((k + 1) * RISER_PI * i * h / length);
        }
    return 0;
}

void riser_measure_free(struct riser_measure *m)
{
    free(m->sum_x);
    free(m->sum_x2);
    free(m->sum_y);
    free(m->sum_y2);
    free(m->min_y);
    free(m->max_y);
    free(m->basis);
    free(m->t);
    free(m->q);
    free(m->st_t);
    free(m->st_y);
    m->sum_x = m->sum_x2 = m->sum_y = m->sum_y2 = m->min_y = m->max_y = NULL;
    m->basis = m->t = m->q = m->st_t = m->st_y = NULL;
}

void riser_measure_add(struct riser_measure *m, double t, const double *x, const double *y)
{
    int n = m->nnode;
    for (int i = 0; i < n; i++) {
        m->sum_x[i] += x[i];
        m->sum_x2[i] += x[i] * x[i];
        m->sum_y[i] += y[i];
        m->sum_y2[i] += y[i] * y[i];
        if (y[i] < m->min_y[i])
            m->min_y[i] = y[i];
        if (y[i] > m->max_y[i])
            m->max_y[i] = y[i];
    }
    if (m->count < m->cap) {
        m->t[m->count] = t;
        for (int k = 0; k < m->nmodes; k++) {
            const double *b = m->basis + (long)k * n;
            double s = 0.0;
            for (int i = 0; i < n; i++)
                s += b[i] * y[i];
            m->q[(long)k * m->cap + m->count] = s;
        }
    }
    if (t >= m->st_from && m->st_count < m->st_cap && m->count % m->st_stride == 0) {
        m->st_t[m->st_count] = t;
        for (int i = 0; i < n; i++)
            m->st_y[m->st_count * n + i] = y[i];
        m->st_count++;
    }
    m->count++;
}

void riser_measure_envelope(const struct riser_measure *m, int i, double d, double out[4])
{
    double c = (double)m->count;
    double my = m->sum_y[i] / c, mx = m->sum_x[i] / c;
    out[0] = sqrt(fmax(m->sum_y2[i] / c - my * my, 0.0)) / d;
    out[1] = 0.5 * (m->max_y[i] - m->min_y[i]) / d;
    out[2] = mx / d;
    out[3] = sqrt(fmax(m->sum_x2[i] / c - mx * mx, 0.0)) / d;
}

/* Zero up-crossing frequency of q - mean(q): (N - 1) / (t_N - t_1), the crossing times linearly
 * interpolated between samples; NaN with fewer than two crossings. */
static double upcross_freq(const double *t, const double *q, long n)
{
    double mean = 0.0, first = 0.0, last = 0.0;
    long nc = 0;
    for (long k = 0; k < n; k++)
        mean += q[k];
    mean /= (double)n;
    for (long k = 1; k < n; k++) {
        double a = q[k - 1] - mean, b = q[k] - mean;
        if (a < 0.0 && b >= 0.0) {
            double tc = t[k - 1] + (t[k] - t[k - 1]) * (-a) / (b - a);
            if (nc == 0)
                first = tc;
            last = tc;
            nc++;
        }
    }
    return nc >= 2 ? (double)(nc - 1) / (last - first) : NAN;
}

void riser_measure_summary(const struct riser_measure *m, double d, struct riser_summary *s)
{
    long ns = m->count < m->cap ? m->count : m->cap;
    double best = -1.0;
    s->dominant_mode = 0;
    s->max_cf_d = s->max_mean_il_d = -DBL_MAX;
    s->z_max_cf = s->z_max_il = 0.0;
    for (int i = 0; i < m->nnode; i++) {
        double e[4], z = m->length * i / (m->nnode - 1);
        riser_measure_envelope(m, i, d, e);
        if (e[1] > s->max_cf_d) {
            s->max_cf_d = e[1];
            s->z_max_cf = z;
        }
        if (e[2] > s->max_mean_il_d) {
            s->max_mean_il_d = e[2];
            s->z_max_il = z;
        }
    }
    for (int k = 0; k < m->nmodes; k++) {
        const double *q = m->q + (long)k * m->cap;
        double mean = 0.0, var = 0.0;
        for (long j = 0; j < ns; j++)
            mean += q[j];
        mean /= (double)ns;
        for (long j = 0; j < ns; j++)
            var += (q[j] - mean) * (q[j] - mean);
        var /= (double)ns;
        if (var > best) {
            best = var;
            s->dominant_mode = k + 1;
        }
    }
    s->mode_rms_d = sqrt(best) / d;
    s->f_cf_hz = upcross_freq(m->t, m->q + (long)(s->dominant_mode - 1) * m->cap, ns);
}

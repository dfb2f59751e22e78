/* Genz's six test integrands on [0, 1]^d and their closed-form integrals,
 * shared by test_sgc.c and bench/bench_sgc.c (the reference numbers of
 * both come from here, never from the library). */
#ifndef VIV_TEST_GENZ_H
#define VIV_TEST_GENZ_H

#include <math.h>

#define GENZ_PI 3.14159265358979323846

/* Genz, "A package for testing multiple integration subroutines" (1987),
 * on [0, 1]^d, with their closed-form integrals. */
enum { OSCILLATORY, PRODUCT_PEAK, CORNER_PEAK, GAUSSIAN, CONTINUOUS, DISCONTINUOUS };

typedef struct {
    int type, d;
    double a[16], u[16];
} genz;

static inline double genz_f(const genz *g, const double *x)
{
    double s = 0, p = 1;
    switch (g->type) {
    case OSCILLATORY:
        for (int i = 0; i < g->d; i++)
            s += g->a[i] * x[i];
        return cos(2 * GENZ_PI * g->u[0] + s);
    case PRODUCT_PEAK:
        for (int i = 0; i < g->d; i++)
            p /= 1.0 / (g->a[i] * g->a[i]) + (x[i] - g->u[i]) * (x[i] - g->u[i]);
        return p;
    case CORNER_PEAK:
        for (int i = 0; i < g->d; i++)
            s += g->a[i] * x[i];
        return pow(1 + s, -(g->d + 1));
    case GAUSSIAN:
        for (int i = 0; i < g->d; i++)
            s += g->a[i] * g->a[i] * (x[i] - g->u[i]) * (x[i] - g->u[i]);
        return exp(-s);
    case CONTINUOUS:
        for (int i = 0; i < g->d; i++)
            s += g->a[i] * fabs(x[i] - g->u[i]);
        return exp(-s);
    default:
        if (x[0] > g->u[0] || (g->d > 1 && x[1] > g->u[1]))
            return 0;
        for (int i = 0; i < g->d; i++)
            s += g->a[i] * x[i];
        return exp(s);
    }
}

static inline double genz_exact(const genz *g)
{
    double p = 1;
    switch (g->type) {
    case OSCILLATORY: { /* Re exp(i 2 pi u1) prod (exp(i a_j) - 1) / (i a_j) */
        double re = cos(2 * GENZ_PI * g->u[0]), im = sin(2 * GENZ_PI * g->u[0]);
        for (int i = 0; i < g->d; i++) {
            double a = g->a[i], fr = sin(a) / a, fi = (1 - cos(a)) / a;
            double r = re * fr - im * fi;
            im = re * fi + im * fr;
            re = r;
        }
        return re;
    }
    case PRODUCT_PEAK:
        for (int i = 0; i < g->d; i++)
            p *= g->a[i] * (atan(g->a[i] * (1 - g->u[i])) + atan(g->a[i] * g->u[i]));
        return p;
    case CORNER_PEAK: { /* 1 / (d! prod a) sum_v (-1)^|v| / (1 + a.v) */
        double sum = 0, fact = 1, pa = 1;
        for (int i = 0; i < g->d; i++) {
            fact *= i + 1;
            pa *= g->a[i];
        }
        for (unsigned v = 0; v < (1u << g->d); v++) {
            double av = 0;
            int bits = 0;
            for (int i = 0; i < g->d; i++)
                if (v & (1u << i)) {
                    av += g->a[i];
                    bits++;
                }
            sum += ((bits & 1) ? -1.0 : 1.0) / (1 + av);
        }
        return sum / (fact * pa);
    }
    case GAUSSIAN:
        for (int i = 0; i < g->d; i++)
            p *= sqrt(GENZ_PI) / (2 * g->a[i]) *
                 (erf(g->a[i] * (1 - g->u[i])) + erf(g->a[i] * g->u[i]));
        return p;
    case CONTINUOUS:
        for (int i = 0; i < g->d; i++)
            p *= (2 - exp(-g->a[i] * g->u[i]) - exp(-g->a[i] * (1 - g->u[i]))) / g->a[i];
        return p;
    default:
        for (int i = 0; i < g->d; i++) {
            double top = i < 2 ? g->u[i] : 1.0;
            p *= (exp(g->a[i] * top) - 1) / g->a[i];
        }
        return p;
    }
}

#endif

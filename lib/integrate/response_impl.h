/* The response handle and its per-thread workers (response.c: the handle; worker.c: one run). */
#ifndef VIV_RESPONSE_IMPL_H
#define VIV_RESPONSE_IMPL_H

#include <stddef.h>

#include "common/internal.h"
#include "viv/integrate.h"

/* What one thread needs to run the model: an integrator and the window's
 * step records. */
typedef struct {
    viv_integrator *ig;
    double *win;
    size_t win_len, win_cap;
    long nfev;
} viv_worker;

struct viv_response {
    double rtol, atol, t_end, window;
    int threads;
    long max_steps; /* the run limit, over every step of one run */
    viv_worker main; /* for single runs */
    long nfev;
    vivp_logger log; /* silent until viv_response_set_log */
    char err[VIV_ERRMSG_SIZE];
};

int vivp_worker_init(viv_worker *w);
void vivp_worker_free(viv_worker *w);

/* One run from s0 and its measures; on failure a message naming U_r in err. */
int vivp_worker_measure(viv_worker *w, const viv_response *r, const viv_model *m,
                       const double *s0, double out[VIV_NMEASURES], double *final, char *err);

/* VIV_EBUDGET with a message in err when no run of r's limit could reach
 * t_end on model m (docs/integrate.md, "Run limit"); 0 otherwise. */
int vivp_worker_check_length(const viv_response *r, const viv_model *m, double t_end, char *err);

/* The time history from the model's initial state at the given times. */
int vivp_worker_sample(viv_worker *w, const viv_response *r, const viv_model *m,
                      const double *times, size_t n, double *states, char *err);

#endif

/*
 * What the riser host measures over its window (docs/riser.md): envelopes
 * along the riser, the modal content of the cross-flow motion, its
 * frequency, and a space-time record of the cross-flow displacement.
 */
#ifndef RISER_MEASURE_H
#define RISER_MEASURE_H

/** Accumulators over the measuring window. */
struct riser_measure {
    int nnode;        /* nodes, ends included */
    int nmodes;       /* pinned-pinned sines projected on */
    double length;
    long count, cap;  /* samples taken, capacity of the modal record */
    double *sum_x, *sum_x2, *sum_y, *sum_y2, *min_y, *max_y; /* per node */
    double *basis;    /* nmodes x nnode: (2/L) * trapezoid weight * sin(n pi z / L) */
    double *t;        /* sample times */
    double *q;        /* modal coordinates, mode-major: q[n * cap + k] */
    /* space-time record of y (every `st_stride`-th sample from `st_from`) */
    double st_from;
    long st_stride, st_count, st_cap;
    double *st_t, *st_y;
};

/** Whole-run summary (over the window). */
struct riser_summary {
    int dominant_mode;   /* sine with the largest r.m.s. projection of y */
    double max_cf_d;     /* largest half peak-to-peak of y / D */
    double z_max_cf;     /* where */
    double max_mean_il_d; /* largest time-mean x / D */
    double z_max_il;     /* where */
    double f_cf_hz;      /* zero up-crossing frequency of the dominant modal coordinate */
    double mode_rms_d;   /* r.m.s. of the dominant modal coordinate / D */
};

/**
 * Prepare for `cap` samples of `nnode` equally spaced nodes over `length`;
 * `st_cap` space-time rows (0: none).  Returns 0 or -1 (out of memory).
 */
int riser_measure_new(struct riser_measure *m, int nnode, double length, int nmodes, long cap,
                      double st_from, long st_stride, long st_cap);
void riser_measure_free(struct riser_measure *m);

/** One sample at time t of the node displacements x (in-line) and y (cross-flow). */
void riser_measure_add(struct riser_measure *m, double t, const double *x, const double *y);

/** The envelope at node i, over the diameter d: cf_rms, cf_max (half p-p), il_mean, il_rms. */
void riser_measure_envelope(const struct riser_measure *m, int i, double d, double out[4]);

/** The summary over the diameter d.  Needs at least 2 samples. */
void riser_measure_summary(const struct riser_measure *m, double d, struct riser_summary *s);

#endif /* RISER_MEASURE_H */

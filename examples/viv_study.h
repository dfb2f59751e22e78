/*
 * viv study: the seed study (study.md) as a table of parts, one figure
 * (or a few close ones) each, one function per file (viv_study_<fig>.c).
 *
 * Adding a figure: write `viv_study_figN.c` defining
 *     const viv_study_part viv_study_figN = {"N", "figN_name", "what it shows", run};
 * declare it below and add it to the table in viv_study.c.  `run` writes
 * DIR/<file>.csv and the PNG with viv_study_write() (or, for more files,
 * viv_study_open()/viv_study_close() and viv_study_plot()); --quick asks
 * it for a reduced version (coarser grids) that finishes in a few seconds.
 */
#ifndef VIV_STUDY_H
#define VIV_STUDY_H

#include "viv_cli.h"

/** What every part gets. */
typedef struct viv_study {
    const char *dir;           /**< output directory (exists) */
    int quick;                 /**< --quick: reduced version */
    int gnuplot;               /**< 1 when gnuplot is on PATH */
    const viv_cli_output *out; /**< --quiet / --progress, for progress bars */
} viv_study;

/** One part of the study. */
typedef struct viv_study_part {
    const char *figure; /**< figure number as in the seed ("2", "4b") */
    const char *file;   /**< DIR/<file>.csv and DIR/<file>.png */
    const char *title;  /**< one line on what it shows, for index.md */
    /** Compute and write the figure.  Returns a VIV_CLI_* code (message printed). */
    int (*run)(const viv_study *st, const struct viv_study_part *part);
} viv_study_part;

/* The parts (one file each); viv_study.c lists them in its table. */
extern const viv_study_part viv_study_fig2; /* viv_study_fig2.c */
extern const viv_study_part viv_study_fig3; /* viv_study_fig3.c */
extern const viv_study_part viv_study_fig4; /* viv_study_fig4.c */
extern const viv_study_part viv_study_fig4b; /* viv_study_fig4b.c: 9-parameter screening */
extern const viv_study_part viv_study_fig5; /* viv_study_fig5.c */
extern const viv_study_part viv_study_fig6; /* viv_study_fig6.c: figures 6 and 7 */
extern const viv_study_part viv_study_da;   /* viv_study_da.c: delayed acceptance */

/**
 * Open DIR/<file>.csv for writing (a temporary name, renamed on close).
 * Returns VIV_CLI_OK or VIV_CLI_FAIL (message printed).
 */
int viv_study_open(const viv_study *st, const char *file, viv_cli_output *o);
/** Close what viv_study_open() opened; see viv_cli_output_close(). */
int viv_study_close(viv_cli_output *o, int status);

/**
 * The usual end of a part: DIR/<part->file>.csv with the `header` line
 * and what `rows(fp, data)` writes, then its PNG from `plot` (gnuplot
 * code as for viv_study_plot(); NULL for none).  Returns a VIV_CLI_* code.
 */
int viv_study_write(const viv_study *st, const viv_study_part *part, const char *header,
                    void (*rows)(FILE *fp, const void *data), const void *data,
                    const char *plot);

/**
 * Draw DIR/<file>.png with gnuplot when it is installed (otherwise do
 * nothing and return VIV_CLI_OK).  `script` is gnuplot code that plots
 * from the variable `csv` (the CSV's path); the terminal, the output,
 * the CSV separator and the header line are already set.
 */
int viv_study_plot(const viv_study *st, const char *file, const char *script);

/**
 * A response handle and a default model (seed defaults, acceleration
 * coupling, t_end 200 s, window 50 s).  Returns VIV_CLI_OK or VIV_CLI_FAIL.
 */
int viv_study_model(viv_model **model, viv_response **response);

/* ------------------------------------------- calibration (viv_study_calib.c) */

/**
 * Integration tolerances inside the likelihood, chosen against sigma =
 * 0.05: against a 1e-12 reference no predicted x/D, y/D is off by more
 * than 8.8e-5 = sigma / 570 over U_r = 1, 3, ..., 12, 6.4 and the corners
 * of the prior box (worst at U_r = 3); rtol 1e-4 would give sigma / 50
 * there.  bench_mcmc prints the table; figure 6 checks that tightening
 * tenfold moves the posterior means by less than 0.1 sd.
 */
#define VIV_STUDY_RTOL 1e-5
#define VIV_STUDY_ATOL 1e-8

/** The true parameters of the synthetic experiment at `ur` (study.md). */
void viv_study_truth(double ur, double *cd0, double *cl0);

/** A time series: `n` samples of t, x/D, y/D (one allocation, owned by `t`). */
typedef struct viv_study_series {
    size_t n;
    double *t, *x, *y;
} viv_study_series;

/**
 * The synthetic data at `ur`: the true model sampled at 50 Hz on [0, 10] s
 * plus Gaussian noise `sigma` (0: the noise-free response) from the
 * point's fixed seed.  Returns a VIV_CLI_* code (message printed).
 */
int viv_study_data(double ur, double sigma, viv_study_series *s);
void viv_study_series_free(viv_study_series *s);

/** One calibration point's settings. */
typedef struct viv_study_calib {
    double ur;
    int chains;
    long samples;
    double rtol, atol;
} viv_study_calib;

/** study.md's settings at `ur` (4 chains x 10000, or 2 x 1000 with --quick). */
void viv_study_calib_default(viv_study_calib *c, const viv_study *st, double ur);

/**
 * Calibrate CD0 in [0.06, 0.24], CL0 in [0.15, 0.60] (uniform priors) on
 * the synthetic data at `c->ur` with DRAM from starts drawn from the prior;
 * `*out` gets the sampler with its samples (the caller frees it).
 */
int viv_study_calibrate(const viv_study *st, const viv_study_calib *c, viv_mcmc **out);

/**
 * The Gaussian log-likelihood (up to its constant) of the synthetic data at
 * `ur` at the `n` points `theta` (CD0, CL0 pairs), integrated with `rtol`,
 * `atol`, into `logl`.  Returns a VIV_CLI_* code (message printed).
 */
int viv_study_loglik(double ur, double rtol, double atol, const double *theta, size_t n,
                     double *logl);

#endif /* VIV_STUDY_H */

/* Surrogate-accelerated calibration at U_r = 6.4 (docs/study.md, "Calibration", last
 * paragraph; beyond the seed):
 *  1. a collocation surrogate of log SS_q over the prior box: viv_sgc's
 *     dimension-adaptive Clenshaw-Curtis grid on (CD0, CL0), fed by ask /
 *     tell with the exact log-likelihood -SS_q / (2 sigma^2) of the data;
 *     saved to DIR/da_surrogate.sgc, one loaded copy per chain (a grid
 *     handle is used by one thread at a time);
 *  2. DRAM with the surrogate as the screening stage of delayed acceptance
 *     (viv_mcmc_set_screening; the posterior stays the exact one), against
 *     figure 6's exact DRAM (the study's shared calibration at 6.4, not run
 *     again): the same data, priors, chains and iterations, the DA chains
 *     started where the exact ones started, with their own seed;
 *  3. da_compare.csv, one row per parameter:
 *     param,mean_exact,sd_exact,mcse_exact,ess_exact,mean_da,sd_da,mcse_da,ess_da,
 *     z_mean,z_sd,runs_exact,runs_da,runs_saved,surrogate_points,exact_stage_accept
 *     with z_mean = (mean_da - mean_exact) / sqrt(mcse_exact^2 + mcse_da^2),
 *     z_sd the same for the sds (standard error of an sd ~ sd / sqrt(2 ESS)),
 *     runs = exact model runs of all chains, runs_saved = 1 - runs_da /
 *     runs_exact, exact_stage_accept = moves kept by the exact stage per
 *     move that passed the screen (how good the surrogate is). */
#include <math.h>
#include <stdlib.h>

#include "study.h"

#define UR 6.4
/* Surrogate: relative tolerance of the dimension-adaptive run on log SS_q,
 * largest 1-D level, and point budget (each point is one 10 s likelihood
 * run, ~1200 in all: under a second).  The exact stage then keeps ~99 % of
 * the screened moves; a 300-point surrogate kept 20 %, too few for
 * --quick's short chains to mix, so --quick builds the same one. */
#define SUR_TOL 1e-6
#define SUR_LEVEL 8
#define SUR_BUDGET 1500
#define MAX_CHAINS 16

static const char *const names[2] = {"CD0", "CL0"};
static const double lo[2] = {0.06, 0.15}, hi[2] = {0.24, 0.60}; /* the prior box */

static const char plot[] =
    "set multiplot layout 1,2 title 'U_r = 6.4: posterior mean +- sd, exact DRAM against "
    "delayed acceptance with the collocation surrogate'\n"
    "set xrange [-0.5:1.5]\n"
    "unset key\n" /* the x tics name the two runs */
    "set autoscale yfix\n"
    "set offsets 0, 0, graph 0.08, graph 0.08\n"
    "set xtics ('exact DRAM' 0, 'delayed acceptance' 1)\n"
    "set ylabel 'C_{D0} [-]'\n"
    "plot csv every ::0::0 using (0):2:3 with yerrorbars pt 7 title 'exact', "
    "'' every ::0::0 using (1):6:7 with yerrorbars pt 5 title 'DA'\n"
    "set ylabel 'C_{L0} [-]'\n"
    "plot csv every ::1::1 using (0):2:3 with yerrorbars pt 7 title 'exact', "
    "'' every ::1::1 using (1):6:7 with yerrorbars pt 5 title 'DA'\n"
    "unset multiplot\n";

/* ------------------------------------------------------------ surrogate */

/* log(-log L) = log(SS_q / (2 sigma^2)) at the grid's needed points, batch
 * by batch, until the adaptive run stops. */
static int build_surrogate(viv_sgc *g, size_t *npoints)
{
    int rc = VIV_CLI_OK;
    size_t n = 0;
    while (rc == VIV_CLI_OK && viv_sgc_grid_needed(g, &n) == 0 && n > 0) {
        double *p = malloc(n * 3 * sizeof *p), *l = p + 2 * n;
        if (!p)
            return viv_cli_fail("study", "out of memory");
        if (viv_sgc_grid_needed_points(g, NULL, p))
            rc = viv_cli_fail("study", "surrogate: %s", viv_sgc_errmsg(g));
        if (rc == VIV_CLI_OK)
            rc = viv_study_loglik(UR, VIV_STUDY_RTOL, VIV_STUDY_ATOL, p, n, l);
        for (size_t k = 0; rc == VIV_CLI_OK && k < n; k++)
            l[k] = log(-l[k]);
        if (rc == VIV_CLI_OK && viv_sgc_grid_load_values(g, l))
            rc = viv_cli_fail("study", "surrogate: %s", viv_sgc_errmsg(g));
        free(p);
    }
    return rc == VIV_CLI_OK ? viv_sgc_grid_size(g, npoints) : rc;
}

/* One surrogate copy per chain. */
typedef struct {
    viv_sgc *g[MAX_CHAINS];
} screen_ctx;

static int screen_loglik(const double *theta, double *logl, int chain, void *user)
{
    const screen_ctx *sc = user;
    double xi[2], v;
    for (int i = 0; i < 2; i++)
        xi[i] = fmin(1.0, fmax(-1.0, 2 * (theta[i] - lo[i]) / (hi[i] - lo[i]) - 1));
    if (viv_sgc_eval(sc->g[chain], 1, xi, &v))
        return 1;
    *logl = -exp(v);
    return 0;
}

/* Build, save and load the per-chain copies; the points used into *npts. */
static int make_screen(const viv_study *st, int chains, screen_ctx *sc, size_t *npts)
{
    char path[4096], err[256];
    viv_sgc *g = NULL;
    if (snprintf(path, sizeof path, "%s/da_surrogate.sgc", st->dir) >= (int)sizeof path)
        return viv_cli_fail("study", "output path too long");
    int rc = viv_sgc_grid_new(&g, 2, 1) ? viv_cli_fail("study", "out of memory") : VIV_CLI_OK;
    for (int i = 0; rc == VIV_CLI_OK && i < 2; i++)
        if (viv_sgc_set_input_range(g, i, lo[i], hi[i]))
            rc = viv_cli_fail("study", "surrogate: %s", viv_sgc_errmsg(g));
    if (rc == VIV_CLI_OK && (viv_sgc_set_budget(g, SUR_BUDGET) ||
                             viv_sgc_grid_adapt_dimension(g, SUR_TOL, SUR_LEVEL)))
        rc = viv_cli_fail("study", "surrogate: %s", viv_sgc_errmsg(g));
    if (rc == VIV_CLI_OK)
        rc = build_surrogate(g, npts);
    /* viv-mpi: every rank built the same grid; rank 0 saves it and every rank loads it (the
     * output directory is shared). */
    if (rc == VIV_CLI_OK && viv_cli_is_root() && viv_sgc_save(g, path))
        rc = viv_cli_fail("study", "surrogate: %s", viv_sgc_errmsg(g));
    rc = viv_cli_dist_agree(rc);
    viv_sgc_grid_free(g);
    for (int k = 0; rc == VIV_CLI_OK && k < chains; k++)
        if (viv_sgc_load(&sc->g[k], path, err, sizeof err))
            rc = viv_cli_fail("study", "surrogate: %s", err);
    return rc;
}

/* ------------------------------------------------------------ calibrations */

/* The exact target of figure 6 on m: the synthetic data's Gaussian likelihood. */
static int attach_data(viv_mcmc *m, viv_mcmc_obs **obs, viv_study_series *s)
{
    viv_model *model = NULL;
    double sigma[2] = {VIV_STUDY_SIGMA, VIV_STUDY_SIGMA};
    int rc = viv_study_data(UR, VIV_STUDY_SIGMA, s);
    if (rc != VIV_CLI_OK)
        return rc;
    int bad = viv_model_new(&model) || viv_model_set_ur(model, UR) ||
              viv_mcmc_obs_new(obs, model) ||
              viv_mcmc_obs_set_tolerances(*obs, VIV_STUDY_RTOL, VIV_STUDY_ATOL) ||
              viv_mcmc_obs_set_params(*obs, names, 2) ||
              viv_mcmc_obs_set_series(*obs, s->t, s->x, s->y, s->n) ||
              viv_mcmc_obs_attach(*obs, m, sigma);
    viv_model_free(model);
    return bad ? viv_cli_fail("study", "delayed acceptance: %s", viv_mcmc_obs_errmsg(*obs))
               : VIV_CLI_OK;
}

static int progress_cb(long done, long total, void *user)
{
    (void)total;
    viv_cli_progress *bar = user;
    viv_cli_progress_add(bar, (size_t)done - bar->done);
    return 0;
}

/* Every chain of m starts where the same chain of `from` started. */
static int same_starts(viv_mcmc *m, const viv_mcmc *from)
{
    long n = viv_mcmc_iterations(from);
    double *theta = malloc(2 * (size_t)n * sizeof *theta);
    int bad = !theta;
    for (int k = 0; !bad && k < viv_mcmc_chains(from); k++)
        bad = viv_mcmc_get_chain(from, k, theta, NULL) || viv_mcmc_set_start(m, k, theta);
    free(theta);
    return bad;
}

/* DRAM at U_r = 6.4 with figure 6's settings, screened by sc and started
 * where the chains of `exact` started. */
static int calibrate(const viv_study *st, const viv_study_calib *c, screen_ctx *sc,
                     const viv_mcmc *exact, unsigned long seed, viv_mcmc **out)
{
    viv_study_series s = {0, NULL, NULL, NULL};
    viv_mcmc_obs *obs = NULL;
    viv_mcmc *m = NULL;
    int rc = viv_mcmc_new(&m, 2) ? viv_cli_fail("study", "out of memory") : VIV_CLI_OK;
    if (rc == VIV_CLI_OK &&
        (viv_mcmc_set_prior_uniform(m, 0, lo[0], hi[0]) ||
         viv_mcmc_set_prior_uniform(m, 1, lo[1], hi[1]) || viv_mcmc_set_chains(m, c->chains) ||
         viv_mcmc_set_samples(m, c->samples) || viv_mcmc_set_seed(m, seed) ||
         viv_mcmc_set_screening(m, screen_loglik, sc) || same_starts(m, exact)))
        rc = viv_cli_fail("study", "delayed acceptance: %s", viv_mcmc_errmsg(m));
    if (rc == VIV_CLI_OK)
        rc = attach_data(m, &obs, &s);
    if (rc == VIV_CLI_OK) {
        viv_cli_progress bar;
        viv_cli_progress_start(&bar, st->out, "delayed acceptance",
                               (size_t)c->samples);
        viv_mcmc_set_progress(m, progress_cb, &bar);
        if (viv_cli_dist_mcmc_run(m))
            rc = viv_cli_fail("study", "delayed acceptance: %s",
                              viv_cli_dist_errmsg(viv_mcmc_errmsg(m)));
        viv_cli_progress_end(&bar);
    }
    viv_mcmc_obs_free(obs);
    viv_study_series_free(&s);
    if (rc != VIV_CLI_OK)
        viv_mcmc_free(m);
    *out = rc == VIV_CLI_OK ? m : NULL;
    return rc;
}

/* Sum over chains of a delayed-acceptance counter, or of accepted moves (-1). */
static long total(const viv_mcmc *m, int which)
{
    long n = 0;
    for (int k = 0; k < viv_mcmc_chains(m); k++) {
        long sc[VIV_MCMC_NSCREEN], c[VIV_MCMC_NCOUNTS];
        viv_mcmc_get_screen_counts(m, k, sc);
        viv_mcmc_get_counts(m, k, c);
        n += which < 0 ? c[VIV_MCMC_ACCEPTED1] + c[VIV_MCMC_ACCEPTED2] : sc[which];
    }
    return n;
}

/* ------------------------------------------------------------ the report */

typedef struct {
    const viv_mcmc *exact, *da;
    long burn;
    size_t npts;
} compare;

static void rows(FILE *fp, const void *data)
{
    const compare *c = data;
    long re = total(c->exact, VIV_MCMC_TARGET_RUNS), rd = total(c->da, VIV_MCMC_TARGET_RUNS);
    double pass = (double)total(c->da, VIV_MCMC_SCREEN_PASSED);
    for (int i = 0; i < 2; i++) {
        double e[VIV_MCMC_NSTATS], d[VIV_MCMC_NSTATS];
        viv_mcmc_summary(c->exact, c->burn, -1, i, e);
        viv_mcmc_summary(c->da, c->burn, -1, i, d);
        double zm = (d[VIV_MCMC_MEAN] - e[VIV_MCMC_MEAN]) /
                    hypot(e[VIV_MCMC_MCSE], d[VIV_MCMC_MCSE]);
        double zs = (d[VIV_MCMC_SD] - e[VIV_MCMC_SD]) /
                    hypot(e[VIV_MCMC_SD] / sqrt(2 * e[VIV_MCMC_ESS]),
                          d[VIV_MCMC_SD] / sqrt(2 * d[VIV_MCMC_ESS]));
        double row[15] = {e[VIV_MCMC_MEAN], e[VIV_MCMC_SD],  e[VIV_MCMC_MCSE],
                          e[VIV_MCMC_ESS],  d[VIV_MCMC_MEAN], d[VIV_MCMC_SD],
                          d[VIV_MCMC_MCSE], d[VIV_MCMC_ESS],  zm,
                          zs,               (double)re,       (double)rd,
                          1.0 - (double)rd / (double)re,      (double)c->npts,
                          (double)total(c->da, -1) / pass};
        fprintf(fp, "%s,", names[i]);
        viv_cli_csv_row(fp, row, 15);
        viv_cli_printf("  delayed acceptance %s: mean %.5g (exact %.5g, z = %+.2f), sd %.3g "
                       "(exact %.3g, z = %+.2f)%s\n",
                       names[i], d[VIV_MCMC_MEAN], e[VIV_MCMC_MEAN], zm, d[VIV_MCMC_SD],
                       e[VIV_MCMC_SD], zs,
                       fabs(zm) < 3 && fabs(zs) < 3 ? "" : "  NOT within 3 MC errors");
    }
    viv_cli_printf("  delayed acceptance: %ld exact model runs against %ld (%.0f %% saved; "
                   "%.0f %% with the surrogate's %zu), exact stage keeps %.0f %% of the "
                   "screened moves\n",
                   rd, re, 100.0 * (1.0 - (double)rd / (double)re),
                   100.0 * (1.0 - (double)(rd + (long)c->npts) / (double)re), c->npts,
                   100.0 * (double)total(c->da, -1) / pass);
}

static int run(const viv_study *st, const viv_study_part *part)
{
    viv_study_calib c;
    viv_study_calib_default(&c, st, UR);
    if (c.chains > MAX_CHAINS)
        return viv_cli_fail("study", "delayed acceptance: at most %d chains", MAX_CHAINS);
    screen_ctx sc = {{NULL}};
    const double ur = UR;
    const viv_study_point *exact = NULL; /* figure 6's calibration, shared */
    viv_mcmc *da = NULL;
    const unsigned long seed = 2090;
    compare cmp = {NULL, NULL, c.samples / 2, 0};
    int rc = viv_study_calibrations(st, &ur, 1, &exact);
    if (rc == VIV_CLI_OK)
        rc = make_screen(st, c.chains, &sc, &cmp.npts);
    if (rc == VIV_CLI_OK)
        rc = calibrate(st, &c, &sc, exact->m, seed, &da);
    if (rc == VIV_CLI_OK) {
        cmp.exact = exact->m;
        cmp.da = da;
        cmp.burn = exact->burn;
        rc = viv_study_write(st, part,
                             "param,mean_exact,sd_exact,mcse_exact,ess_exact,mean_da,sd_da,"
                             "mcse_da,ess_da,z_mean,z_sd,runs_exact,runs_da,runs_saved,"
                             "surrogate_points,exact_stage_accept",
                             rows, &cmp, plot);
    }
    viv_mcmc_free(da);
    for (int k = 0; k < MAX_CHAINS; k++)
        viv_sgc_grid_free(sc.g[k]);
    return rc;
}

const viv_study_part viv_study_da = {
    "DA", "da_compare",
    "surrogate-accelerated calibration at U_r = 6.4 (beyond the seed): delayed-acceptance DRAM "
    "screened by a dimension-adaptive collocation surrogate of log SS_q over the prior box "
    "(da_surrogate.sgc) against figure 6's exact DRAM from the same starts; posterior means and "
    "sds agree within Monte Carlo error (z columns) at a fraction of the exact model runs",
    run};

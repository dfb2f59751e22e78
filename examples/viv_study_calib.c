/* The calibration pieces of the study (study.md, "Synthetic experiment"
 * and "Calibration"): the true parameters, the synthetic data, and a DRAM
 * calibration of CD0, CL0 at one U_r, shared by the figure parts. */
#include <math.h>
#include <stdlib.h>

#include "viv_study.h"

#define SIGMA 0.05
#define RATE 50.0   /* Hz */
#define T_DATA 10.0 /* s */

void viv_study_truth(double ur, double *cd0, double *cl0)
{
    double g = exp(-pow((ur - 6.5) / 1.5, 2));
    *cd0 = 0.12 * (1 + 0.3 * g);
    *cl0 = 0.30 * (1 + 0.6 * g);
}

/* The noise seed of each calibration point: fixed, different per U_r. */
static unsigned long data_seed(double ur) { return 2026 + (unsigned long)(10 * ur + 0.5); }

/* An observation model on the true model at U_r, likelihood tolerances. */
static int truth_obs(double ur, viv_mcmc_obs **obs)
{
    viv_model *m = NULL;
    double cd0, cl0;
    viv_study_truth(ur, &cd0, &cl0);
    int bad = viv_model_new(&m) || viv_model_set_ur(m, ur) || viv_model_set(m, "CD0", cd0) ||
              viv_model_set(m, "CL0", cl0) || viv_mcmc_obs_new(obs, m) ||
              viv_mcmc_obs_set_tolerances(*obs, VIV_STUDY_RTOL, VIV_STUDY_ATOL);
    viv_model_free(m);
    return bad ? viv_cli_fail("study", "cannot set up the true model at U_r = %g", ur) : VIV_CLI_OK;
}

int viv_study_data(double ur, double sigma, viv_study_series *s)
{
    s->n = (size_t)(T_DATA * RATE + 1e-9) + 1;
    s->t = malloc(3 * s->n * sizeof *s->t);
    if (!s->t)
        return viv_cli_fail("study", "out of memory");
    s->x = s->t + s->n;
    s->y = s->x + s->n;
    for (size_t k = 0; k < s->n; k++)
        s->t[k] = (double)k / RATE;
    viv_mcmc_obs *obs = NULL;
    int rc = truth_obs(ur, &obs);
    if (rc == VIV_CLI_OK && viv_mcmc_obs_synth(obs, s->t, s->n, sigma, data_seed(ur), s->x, s->y))
        rc = viv_cli_fail("study", "synthetic data at U_r = %g: %s", ur, viv_mcmc_obs_errmsg(obs));
    viv_mcmc_obs_free(obs);
    if (rc != VIV_CLI_OK)
        viv_study_series_free(s);
    return rc;
}

void viv_study_series_free(viv_study_series *s)
{
    free(s->t);
    s->t = s->x = s->y = NULL;
}

static int progress_cb(long done, long total, void *user)
{
    (void)total;
    viv_cli_progress *bar = user;
    viv_cli_progress_add(bar, (size_t)done - bar->done);
    return 0;
}

/* Priors, chains and data: study.md's calibration on a ready sampler. */
static int configure(viv_mcmc *m, const viv_study_calib *c, viv_mcmc_obs *obs,
                     const viv_study_series *s)
{
    static const char *const names[2] = {"CD0", "CL0"};
    double sigma[2] = {SIGMA, SIGMA};
    return viv_mcmc_set_prior_uniform(m, 0, 0.06, 0.24) ||
           viv_mcmc_set_prior_uniform(m, 1, 0.15, 0.60) || viv_mcmc_set_chains(m, c->chains) ||
           viv_mcmc_set_samples(m, c->samples) || viv_mcmc_set_seed(m, data_seed(c->ur)) ||
           viv_mcmc_obs_set_tolerances(obs, c->rtol, c->atol) ||
           viv_mcmc_obs_set_params(obs, names, 2) ||
           viv_mcmc_obs_set_series(obs, s->t, s->x, s->y, s->n) ||
           viv_mcmc_obs_attach(obs, m, sigma);
}

int viv_study_calibrate(const viv_study *st, const viv_study_calib *c, viv_mcmc **out)
{
    viv_study_series s;
    viv_mcmc_obs *obs = NULL;
    viv_mcmc *m = NULL;
    *out = NULL;
    int rc = viv_study_data(c->ur, SIGMA, &s);
    if (rc != VIV_CLI_OK)
        return rc;
    rc = truth_obs(c->ur, &obs);
    if (rc == VIV_CLI_OK && (viv_mcmc_new(&m, 2) || configure(m, c, obs, &s)))
        rc = viv_cli_fail("study", "calibration set-up at U_r = %g: %s %s", c->ur,
                          m ? viv_mcmc_errmsg(m) : "", viv_mcmc_obs_errmsg(obs));
    if (rc == VIV_CLI_OK) {
        viv_cli_progress bar;
        char label[64];
        snprintf(label, sizeof label, "calibration U_r = %g", c->ur);
        viv_cli_progress_start(&bar, st->out, label, (size_t)c->samples);
        viv_mcmc_set_progress(m, progress_cb, &bar);
        if (viv_mcmc_run(m))
            rc = viv_cli_fail("study", "calibration at U_r = %g: %s", c->ur, viv_mcmc_errmsg(m));
        viv_cli_progress_end(&bar);
    }
    viv_mcmc_obs_free(obs); /* the run is over: the sampler keeps its samples */
    viv_study_series_free(&s);
    if (rc != VIV_CLI_OK) {
        viv_mcmc_free(m);
        return rc;
    }
    *out = m;
    return VIV_CLI_OK;
}

int viv_study_loglik(double ur, double rtol, double atol, const double *theta, size_t n,
                     double *logl)
{
    static const char *const names[2] = {"CD0", "CL0"};
    viv_study_series s;
    viv_mcmc_obs *obs = NULL;
    int rc = viv_study_data(ur, SIGMA, &s);
    if (rc != VIV_CLI_OK)
        return rc;
    double *pred = malloc(2 * s.n * sizeof *pred);
    rc = pred ? truth_obs(ur, &obs) : viv_cli_fail("study", "out of memory");
    if (rc == VIV_CLI_OK &&
        (viv_mcmc_obs_set_tolerances(obs, rtol, atol) || viv_mcmc_obs_set_params(obs, names, 2) ||
         viv_mcmc_obs_set_series(obs, s.t, s.x, s.y, s.n)))
        rc = viv_cli_fail("study", "log-likelihood at U_r = %g: %s", ur, viv_mcmc_obs_errmsg(obs));
    for (size_t i = 0; i < n && rc == VIV_CLI_OK; i++) {
        if (viv_mcmc_obs_predict(obs, theta + 2 * i, pred)) {
            rc = viv_cli_fail("study", "log-likelihood at U_r = %g: %s", ur,
                              viv_mcmc_obs_errmsg(obs));
            break;
        }
        double ss = 0;
        for (size_t k = 0; k < s.n; k++)
            ss += (s.x[k] - pred[k]) * (s.x[k] - pred[k]) +
                  (s.y[k] - pred[s.n + k]) * (s.y[k] - pred[s.n + k]);
        logl[i] = -ss / (2 * SIGMA * SIGMA);
    }
    free(pred);
    viv_mcmc_obs_free(obs);
    viv_study_series_free(&s);
    return rc;
}

void viv_study_calib_default(viv_study_calib *c, const viv_study *st, double ur)
{
    c->ur = ur;
    c->chains = st->quick ? 2 : 4;
    c->samples = st->quick ? 1000 : 10000;
    c->rtol = VIV_STUDY_RTOL;
    c->atol = VIV_STUDY_ATOL;
}

/* Bayesian calibration of the lift coefficient CL0 at U_r = 6.4 from
 * synthetic data: x/D and y/D of the model over 10 s at 20 Hz plus Gaussian
 * noise (sigma = 0.05), then DRAM with a uniform prior CL0 in [0.15, 0.60],
 * 4 chains of 1000 iterations (the first half dropped as burn-in), the
 * time-series likelihood integrated at rtol 1e-5, atol 1e-8.  Prints the
 * posterior summary and checks it: the true CL0 inside the 95 % interval,
 * split-R-hat below 1.1 (exit status 1 otherwise). */
#include <stdio.h>
#include <viv.h>

#define NT 200 /* samples at t = 0.05, 0.10, ..., 10 s */
#define ITERS 1000

int main(void)
{
    static const char *const names[1] = {"CL0"};
    const double sigma[2] = {0.05, 0.05}; /* noise sd of x/D and of y/D */
    double t[NT], x_d[NT], y_d[NT], truth = 0, s[VIV_MCMC_NSTATS];
    viv_model *model = NULL;
    viv_mcmc_obs *obs = NULL;
    viv_mcmc *mcmc = NULL;
    for (int i = 0; i < NT; i++)
        t[i] = (i + 1) / 20.0;
    int rc = viv_model_new(&model);
    if (rc == VIV_OK)
        rc = viv_model_set_ur(model, 6.4);
    if (rc == VIV_OK)
        rc = viv_model_get(model, "CL0", &truth); /* the data come from the default CL0 */
    if (rc == VIV_OK)
        rc = viv_mcmc_obs_new(&obs, model);
    if (rc == VIV_OK)
        rc = viv_mcmc_obs_synth(obs, t, NT, sigma[0], 7, x_d, y_d);
    if (rc == VIV_OK)
        rc = viv_mcmc_obs_set_series(obs, t, x_d, y_d, NT);
    if (rc == VIV_OK)
        rc = viv_mcmc_obs_set_params(obs, names, 1);
    if (rc == VIV_OK)
        rc = viv_mcmc_obs_set_tolerances(obs, 1e-5, 1e-8);
    if (rc == VIV_OK)
        rc = viv_mcmc_new(&mcmc, 1);
    if (rc == VIV_OK)
        rc = viv_mcmc_set_param_name(mcmc, 0, names[0]);
    if (rc == VIV_OK)
        rc = viv_mcmc_set_prior_uniform(mcmc, 0, 0.15, 0.60);
    if (rc == VIV_OK)
        rc = viv_mcmc_set_chains(mcmc, 4); /* before attach: one workspace per chain */
    if (rc == VIV_OK)
        rc = viv_mcmc_set_samples(mcmc, ITERS);
    if (rc == VIV_OK)
        rc = viv_mcmc_set_seed(mcmc, 1);
    if (rc == VIV_OK)
        rc = viv_mcmc_obs_attach(obs, mcmc, sigma);
    if (rc == VIV_OK)
        rc = viv_mcmc_run(mcmc); /* DRAM, the chains in parallel */
    if (rc == VIV_OK)
        rc = viv_mcmc_summary(mcmc, ITERS / 2, -1, 0, s);
    if (rc != VIV_OK) {
        fprintf(stderr, "calibrate: %s: %s%s\n", viv_strerror(rc),
                obs ? viv_mcmc_obs_errmsg(obs) : "", mcmc ? viv_mcmc_errmsg(mcmc) : "");
        rc = 1;
    } else {
        for (int k = 0; k < VIV_MCMC_NSTATS; k++)
            printf("%s%s", k ? "," : "param,truth,", viv_mcmc_stat_name(k));
        printf("\n%s,%g", names[0], truth);
        for (int k = 0; k < VIV_MCMC_NSTATS; k++)
            printf(",%.6g", s[k]);
        int covered = s[VIV_MCMC_Q025] <= truth && truth <= s[VIV_MCMC_Q975];
        int mixed = s[VIV_MCMC_RHAT] < 1.1;
        printf("\ncheck: truth in 95%% interval: %s; R-hat < 1.1: %s\n", covered ? "ok" : "FAIL",
               mixed ? "ok" : "FAIL");
        rc = covered && mixed ? 0 : 1;
    }
    viv_mcmc_free(mcmc);
    viv_mcmc_obs_free(obs);
    viv_model_free(model);
    return rc;
}

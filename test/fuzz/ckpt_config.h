/* The sampler configuration of the checkpoint harness and its seed
 * generator (mkseeds.c): a checkpoint only resumes on the configuration
 * that wrote it. */
#ifndef VIV_FUZZ_CKPT_CONFIG_H
#define VIV_FUZZ_CKPT_CONFIG_H

#include <stdlib.h>

#include "viv.h"

enum { CKPT_D = 2, CKPT_CHAINS = 2, CKPT_SAMPLES = 40 };
#define CKPT_BOUND 5.0

static inline int ckpt_loglik(const double *th, double *logl, int chain, void *user)
{
    (void)chain, (void)user;
    *logl = -0.5 * (th[0] * th[0] + (th[1] - th[0]) * (th[1] - th[0]));
    return 0;
}

/* DRAM adapting from iteration 5, so that a checkpoint holds an adapted
 * covariance and proposal factor. */
static inline viv_mcmc *ckpt_config(const char *ckpt)
{
    viv_mcmc *m = NULL;
    if (viv_mcmc_new(&m, CKPT_D) != VIV_OK)
        abort();
    int rc = 0;
    for (int i = 0; i < CKPT_D; i++)
        rc |= viv_mcmc_set_prior_uniform(m, i, -CKPT_BOUND, CKPT_BOUND);
    rc |= viv_mcmc_set_loglik(m, ckpt_loglik, NULL);
    rc |= viv_mcmc_set_sampler(m, VIV_MCMC_DRAM);
    rc |= viv_mcmc_set_chains(m, CKPT_CHAINS);
    rc |= viv_mcmc_set_samples(m, CKPT_SAMPLES);
    rc |= viv_mcmc_set_seed(m, 7);
    rc |= viv_mcmc_set_adaptation(m, 5, 2, 1e-8);
    rc |= viv_mcmc_set_block(m, 10);
    if (ckpt)
        rc |= viv_mcmc_set_checkpoint(m, ckpt, 10);
    if (rc)
        abort();
    return m;
}

#endif

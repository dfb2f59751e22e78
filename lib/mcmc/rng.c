/* The random generators of the chains and of synthetic data: GSL's
 * mt19937, allocated by the library rather than by gsl_rng_alloc, whose
 * allocation failure calls GSL's error handler, and the default handler
 * aborts the host.  This way an exhausted memory is a VIV_ENOMEM. */
#include <stdlib.h>

#include "mcmc_impl.h"

gsl_rng *vivp_rng_new(void)
{
    gsl_rng *r = vivp_malloc(sizeof *r);
    if (!r)
        return NULL;
    /* gsl_rng_alloc fills the same two fields (gsl_rng.h): the type and its state. */
    r->type = gsl_rng_mt19937;
    r->state = vivp_calloc(1, r->type->size);
    if (!r->state) {
        free(r);
        return NULL;
    }
    gsl_rng_set(r, 0); /* gsl_rng_alloc's default seed (gsl_rng_default_seed) */
    return r;
}

void vivp_rng_free(gsl_rng *r)
{
    if (!r)
        return;
    free(r->state);
    free(r);
}

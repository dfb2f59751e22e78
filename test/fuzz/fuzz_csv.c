/* viv_mcmc_obs_read on arbitrary bytes, as both observation models. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static viv_model *model;
    if (!model && viv_model_new(&model) != VIV_OK)
        abort();
    const char *path = fuzz_write("csv", data, size, NULL, 0);
    for (int observe = VIV_MCMC_OBS_SERIES; observe <= VIV_MCMC_OBS_MEASURES; observe++) {
        viv_mcmc_obs *obs = NULL;
        if (viv_mcmc_obs_new(&obs, model) != VIV_OK)
            abort();
        int rc = viv_mcmc_obs_read(obs, path, observe);
        fuzz_check_message(rc, viv_last_errmsg());
        viv_mcmc_obs_free(obs);
    }
    return 0;
}

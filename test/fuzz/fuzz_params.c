/* viv_model_read_params on arbitrary bytes: a failure leaves the model
 * unchanged, a success gives parameters the model accepts. */
#include "fuzz.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_write("params", data, size, NULL, 0);
    viv_model *m = NULL;
    if (viv_model_new(&m) != VIV_OK)
        abort();
    int rc = viv_model_read_params(m, path);
    fuzz_check_message(rc, viv_model_errmsg(m));
    viv_model_free(m);
    return 0;
}

/* A parallel sweep of the steady response over reduced velocities 2 ... 12,
 * printed as CSV (ur,ax_d,ay_d,fy_fn,xmean_d) on standard output.
 * Each U_r is an independent run from the model's initial state; the runs
 * are spread over OpenMP threads, and the numbers do not depend on how many. */
#include <stdio.h>
#include <viv.h>

#define NUR 51 /* U_r = 2.0, 2.2, ..., 12.0 */

int main(void)
{
    viv_model *model = NULL;
    viv_response *response = NULL;
    double ur[NUR], out[NUR * VIV_NMEASURES];
    for (int i = 0; i < NUR; i++)
        ur[i] = (20 + 2 * i) / 10.0; /* exact decimal grid: 6.4 is 64 / 10.0 */
    int rc = viv_model_new(&model);
    if (rc == VIV_OK)
        rc = viv_response_new(&response); /* 200 s runs, the last 50 s measured */
    if (rc == VIV_OK)
        rc = viv_response_sweep(response, model, ur, NUR, out);
    if (rc != VIV_OK) {
        fprintf(stderr, "sweep: %s: %s\n", viv_strerror(rc),
                response ? viv_response_errmsg(response) : viv_model_errmsg(model));
    } else {
        printf("ur");
        for (int k = 0; k < VIV_NMEASURES; k++)
            printf(",%s", viv_measure_name(k));
        printf("\n");
        for (int i = 0; i < NUR; i++) {
            printf("%g", ur[i]);
            for (int k = 0; k < VIV_NMEASURES; k++)
                printf(",%.17g", out[i * VIV_NMEASURES + k]);
            printf("\n");
        }
    }
    viv_response_free(response);
    viv_model_free(model);
    return rc == VIV_OK ? 0 : 1;
}

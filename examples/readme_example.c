/* The steady response of the seed's cylinder at a reduced velocity of 6.4. */
#include <stdio.h>
#include <viv.h>

int main(void)
{
    viv_model *model = NULL;
    viv_response *response = NULL;
    double m[VIV_NMEASURES]; /* ax_d, ay_d, fy_fn, xmean_d */
    int rc = viv_model_new(&model); /* seed defaults, acceleration coupling */
    if (rc == 0)
        rc = viv_response_new(&response); /* 200 s run, last 50 s measured */
    if (rc == 0)
        rc = viv_model_set_ur(model, 6.4); /* U_r = U / (f_n D) */
    if (rc == 0)
        rc = viv_response_compute(response, model, m, NULL);
    if (rc == 0)
        printf("U_r = 6.4: ax/D = %.4f, ay/D = %.4f, f/f_n = %.4f\n", m[VIV_AX_D],
               m[VIV_AY_D], m[VIV_FY_FN]);
    else
        fprintf(stderr, "libviv: %s: %s\n", viv_strerror(rc), viv_response_errmsg(response));
    viv_response_free(response);
    viv_model_free(model);
    return rc == 0 ? 0 : 1;
}

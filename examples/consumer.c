/* The smallest program against an installed libviv, built with
 *     cc consumer.c $(pkg-config --cflags --libs viv)
 * It checks that headers and library are from the same release, then prints
 * the four response measures at U_r = 6.4 over a short run (20 s, the last
 * 10 s measured) in full precision: the row `viv sweep --ur 6.4 --t-end 20
 * --window 10` prints after its U_r. */
#include <stdio.h>
#include <viv.h>

int main(void)
{
    if (viv_version_number() != VIV_VERSION_NUMBER) {
        fprintf(stderr, "library %d, headers %d\n", viv_version_number(), VIV_VERSION_NUMBER);
        return 1;
    }
    viv_model *m = NULL;
    viv_response *r = NULL;
    double out[VIV_NMEASURES];
    int rc = viv_model_new(&m);
    if (!rc)
        rc = viv_response_new(&r);
    if (!rc)
        rc = viv_model_set_ur(m, 6.4);
    if (!rc)
        rc = viv_response_set_times(r, 20, 10);
    if (!rc)
        rc = viv_response_compute(r, m, out, NULL);
    if (!rc)
        printf("%.17g,%.17g,%.17g,%.17g\n", out[0], out[1], out[2], out[3]);
    else
        fprintf(stderr, "consumer: %s\n", viv_strerror(rc));
    viv_response_free(r);
    viv_model_free(m);
    return rc ? 1 : 0;
}

/* One model run with named parameters overridden (model_run.h). */
#include <stdio.h>

#include "model_run.h"
#include "response_impl.h"

void vivp_run_settings_of(const viv_response *r, vivp_run_settings *s)
{
    s->rtol = r ? r->rtol : VIV_RESPONSE_RTOL_DEFAULT;
    s->atol = r ? r->atol : VIV_RESPONSE_ATOL_DEFAULT;
    s->t_end = r ? r->t_end : VIV_RESPONSE_T_END_DEFAULT;
    s->window = r ? r->window : VIV_RESPONSE_WINDOW_DEFAULT;
    s->max_steps = r ? r->max_steps : VIV_RESPONSE_MAX_STEPS_DEFAULT;
}

int vivp_run_check_length(const viv_response *r, const viv_model *model, double t_end, char *err)
{
    return vivp_worker_check_length(r, model, t_end, err);
}

int vivp_run_configure(viv_response *r, const vivp_run_settings *s)
{
    int rc = viv_response_set_tolerances(r, s->rtol, s->atol);
    if (rc == 0)
        rc = viv_response_set_times(r, s->t_end, s->window);
    if (rc == 0)
        rc = viv_response_set_threads(r, 1);
    if (rc == 0)
        rc = viv_response_set_max_steps(r, s->max_steps);
    return rc;
}

int vivp_model_set_named(viv_model *model, int n, const char *const *names,
                         const double *values)
{
    int rc = VIV_OK;
    for (int i = 0; rc == 0 && i < n; i++)
        rc = viv_model_set(model, names[i], values[i]);
    return rc;
}

int vivp_model_run(const viv_model *base, int n, const char *const *names, const double *values,
                   const vivp_run_settings *s, double out[VIV_NMEASURES], char *err)
{
    viv_model *m = NULL;
    viv_response *r = NULL;
    int rc = viv_model_copy(&m, base);
    if (rc == 0)
        rc = vivp_model_set_named(m, n, names, values);
    if (rc == 0)
        rc = viv_response_new(&r);
    if (rc == 0)
        rc = vivp_run_configure(r, s);
    if (rc == 0)
        rc = viv_response_compute(r, m, out, NULL);
    if (rc != 0 && err) {
        const char *why = r ? viv_response_errmsg(r) : "";
        if (!*why)
            why = m ? viv_model_errmsg(m) : "out of memory";
        snprintf(err, VIV_ERRMSG_SIZE, "%s", why);
    }
    viv_response_free(r);
    viv_model_free(m);
    return rc;
}

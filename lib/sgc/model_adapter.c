/* The VIV model as a collocation callback: one response run per point,
 * with the uncertain parameters set by name on a private model copy, so
 * that the driver may call it from many threads at once. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "integrate/model_run.h"
#include "sgc_impl.h"

struct viv_sgc_model {
    viv_model *model;
    vivp_run_settings run;
    int nparam;
    char **names;
};

/* The message into the caller's buffer and the thread's last error. */
static int fail_msg(char *buf, size_t size, int code, const char *what)
{
    vivp_fail(NULL, code, "%s", what);
    if (buf && size)
        snprintf(buf, size, "%s", what);
    return code;
}

void viv_sgc_model_free(viv_sgc_model *ctx)
{
    if (!ctx)
        return;
    for (int i = 0; ctx->names && i < ctx->nparam; i++)
        free(ctx->names[i]);
    free(ctx->names);
    viv_model_free(ctx->model);
    free(ctx);
}

int viv_sgc_model_new(viv_sgc_model **out, const viv_model *model, const viv_response *response,
                      int nparam, const char *const *names, char *errmsg, size_t errmsg_size)
{
    char msg[VIV_ERRMSG_SIZE];
    if (!out || !model || !names)
        return fail_msg(errmsg, errmsg_size, VIV_EINVAL, "output, model or names are NULL");
    if (nparam < 1 || nparam > VIV_SGC_MAX_DIM) {
        snprintf(msg, sizeof msg, "nparam = %d is invalid: need 1 ... %d", nparam,
                 VIV_SGC_MAX_DIM);
        return fail_msg(errmsg, errmsg_size, VIV_EINVAL, msg);
    }
    for (int i = 0; i < nparam; i++) {
        double v;
        if (!names[i] || viv_model_get(model, names[i], &v) != VIV_OK) {
            snprintf(msg, sizeof msg, "uncertain parameter %d (%s) is not a model parameter", i,
                     names[i] ? names[i] : "NULL");
            return fail_msg(errmsg, errmsg_size, VIV_EINVAL, msg);
        }
    }
    viv_sgc_model *c = vivp_calloc(1, sizeof *c);
    if (!c || !(c->names = vivp_calloc((size_t)nparam, sizeof *c->names)) ||
        viv_model_copy(&c->model, model) != VIV_OK) {
        viv_sgc_model_free(c);
        return fail_msg(errmsg, errmsg_size, VIV_ENOMEM, "out of memory for the model context");
    }
    c->nparam = nparam;
    for (int i = 0; i < nparam; i++) {
        size_t len = strlen(names[i]) + 1;
        if (!(c->names[i] = vivp_malloc(len))) {
            viv_sgc_model_free(c);
            return fail_msg(errmsg, errmsg_size, VIV_ENOMEM,
                            "out of memory for the parameter names");
        }
        memcpy(c->names[i], names[i], len);
    }
    vivp_run_settings_of(response, &c->run);
    *out = c;
    return VIV_OK;
}

int viv_sgc_model_point(const double *param, double *out, void *user)
{
    const viv_sgc_model *c = user;
    if (!c || !param || !out)
        return vivp_fail_null(NULL, __func__, !c ? "user" : !param ? "param" : "out");
    return vivp_model_run(c->model, c->nparam, (const char *const *)c->names, param, &c->run, out,
                          NULL);
}

/* The handle's log callback, and what adaptive runs report through it. */
#include "sgc_impl.h"

int viv_sgc_set_log(viv_sgc *s, viv_log_fn fn, void *user)
{
    if (!s)
        return vivp_fail_null(NULL, __func__, "s");
    s->log = (vivp_logger){fn, fn ? user : NULL};
    return VIV_OK;
}

int viv_sgc_get_log(const viv_sgc *s, viv_log_fn *fn, void **user)
{
    if (!s || !fn || !user)
        return vivp_fail_null(NULL, __func__, !s ? "s" : !fn ? "fn" : "user");
    *fn = s->log.fn;
    *user = s->log.user;
    return VIV_OK;
}

void vivp_sgc_log_stop(const viv_sgc *s)
{
    switch (s->status) {
    case VIV_SGC_BUDGET:
        vivp_log(&s->log, VIV_LOG_WARNING,
                 "adaptive run stopped at the point budget (%zu) with %zu points: the tolerance "
                 "%g is not met",
                 s->budget, s->np, s->tol);
        break;
    case VIV_SGC_MAX_LEVEL:
        vivp_log(&s->log, VIV_LOG_WARNING,
                 "adaptive run stopped at the maximum level %d with %zu points: the tolerance %g "
                 "is not met",
                 s->max_level, s->np, s->tol);
        break;
    case VIV_SGC_CONVERGED:
        vivp_log(&s->log, VIV_LOG_INFO,
                 "adaptive run converged to the tolerance %g with %zu points", s->tol, s->np);
        break;
    default:
        break;
    }
}

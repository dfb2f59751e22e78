/* The model's right-hand side, fluid force and wake oscillators. */
#include <math.h>

#include "model_impl.h"
#include "model_kernels.h"

double vivp_model_natural_frequency(const viv_model *m)
{
    return sqrt(m->p[P_H] / (m->p[P_MS] + m->p[P_MA])) / (2.0 * VIV_PI);
}

void vivp_model_coeffs_init(const viv_model *m, viv_model_coeffs *c)
{
    const double *p = m->p;
    double mass = p[P_MS] + p[P_MA];
    c->inv_m = 1.0 / mass;
    c->rs = p[P_RS];
    c->h = p[P_H];
    c->U = m->ur * vivp_model_natural_frequency(m) * p[P_D];
    c->half_rho_d = 0.5 * p[P_RHO] * p[P_D];
    c->cl0_half = 0.5 * p[P_CL0];
    c->cd0 = p[P_CD0];
    c->k = p[P_K];
    c->cdfl_half = 0.5 * p[P_CDFL];
    c->omega = 2.0 * VIV_PI * p[P_ST] * c->U / p[P_D];
    c->omega2 = c->omega * c->omega;
    c->ex2w = 2.0 * p[P_EX] * c->omega;
    c->eyw = p[P_EY] * c->omega;
    c->four_w2 = 4.0 * c->omega2;
    c->ax_d = p[P_AX] / p[P_D];
    c->ay_d = p[P_AY] / p[P_D];
    c->coupling = m->coupling;
}

/* The three helpers below are `inline` so that gcc folds them into
 * vivp_model_coeffs_rhs, the integrator's hot path (at -O2 it kept them as
 * calls: the job ran 10% slower, same results to the bit). */

/* Lift and drag coefficients, then the force along and across the
 * relative velocity (U - x', -y'). */
static inline void fluid_force(const viv_model_coeffs *c, double xd, double yd, double w,
                               double q, double out[4])
{
    model_fluid_force(c->half_rho_d, c->cl0_half, c->cd0, c->k, c->cdfl_half, c->U, xd, yd, w, q,
                      out);
}

/* Wake oscillators (3)-(4) driven by the coupling terms cx, cy. */
static inline void wake_rhs(const viv_model_coeffs *c, const double wake[4], double cx,
                            double cy, double dwake[4])
{
    model_wake_rhs(c->ex2w, c->four_w2, c->eyw, c->omega2, c->ax_d, c->ay_d, wake, cx, cy, dwake);
}

/* The coupling terms from the motion (x, x', x'', y, y', y''). */
static inline void coupling_terms(const viv_model_coeffs *c, const double motion[6],
                                  double *cx, double *cy)
{
    switch (c->coupling) {
    case VIV_COUPLING_VELOCITY:
        *cx = c->omega * motion[1];
        *cy = c->omega * motion[4];
        break;
    case VIV_COUPLING_DISPLACEMENT:
        *cx = c->omega2 * motion[0];
        *cy = c->omega2 * motion[3];
        break;
    default:
        *cx = motion[2];
        *cy = motion[5];
        break;
    }
}

void vivp_model_coeffs_rhs(const viv_model_coeffs *c, const double *s, double *ds)
{
    double f[4];
    fluid_force(c, s[1], s[3], s[4], s[6], f);
    double xdd = (f[2] - c->rs * s[1] - c->h * s[0]) * c->inv_m;
    double ydd = (f[3] - c->rs * s[3] - c->h * s[2]) * c->inv_m;
    double motion[6] = {s[0], s[1], xdd, s[2], s[3], ydd};
    double cx, cy;
    coupling_terms(c, motion, &cx, &cy);
    ds[0] = s[1];
    ds[1] = xdd;
    ds[2] = s[3];
    ds[3] = ydd;
    wake_rhs(c, s + 4, cx, cy, ds + 4);
}

int viv_model_rhs(const viv_model *model, double t, const double s[VIV_MODEL_NSTATE],
                  double ds[VIV_MODEL_NSTATE])
{
    (void)t;
    if (!model)
        return vivp_fail_null(NULL, __func__, "model");
    /* A const handle: the messages go to viv_last_errmsg() only. */
    if (!s || !ds)
        return vivp_fail(NULL, VIV_EINVAL, "viv_model_rhs: state or output is NULL");
    if (!vivp_all_finite(s, VIV_MODEL_NSTATE))
        return vivp_fail(NULL, VIV_EINVAL, "viv_model_rhs: state is not finite");
    viv_model_coeffs c;
    vivp_model_coeffs_init(model, &c);
    vivp_model_coeffs_rhs(&c, s, ds);
    return VIV_OK;
}

int viv_model_rhs_callback(double t, const double *s, double *ds, void *user)
{
    (void)t;
    if (!user)
        return -1;
    viv_model_coeffs c;
    vivp_model_coeffs_init((const viv_model *)user, &c);
    vivp_model_coeffs_rhs(&c, s, ds);
    return 0;
}

int viv_model_forces(const viv_model *model, const double s[VIV_MODEL_NSTATE], double out[4])
{
    if (!model)
        return vivp_fail_null(NULL, __func__, "model");
    if (!s)
        return vivp_fail(NULL, VIV_EINVAL, "viv_model_forces: state is NULL");
    return viv_model_fluid_force(model, s[1], s[3], s[4], s[6], out);
}

int viv_model_fluid_force(const viv_model *model, double xdot, double ydot, double w, double q,
                          double out[4])
{
    if (!model)
        return vivp_fail_null(NULL, __func__, "model");
    if (!out) /* a const handle: viv_last_errmsg() only */
        return vivp_fail(NULL, VIV_EINVAL, "viv_model_forces: output is NULL");
    double in[4] = {xdot, ydot, w, q};
    if (!vivp_all_finite(in, 4))
        return vivp_fail(NULL, VIV_EINVAL, "viv_model_forces: state is not finite");
    viv_model_coeffs c;
    vivp_model_coeffs_init(model, &c);
    fluid_force(&c, xdot, ydot, w, q, out);
    return VIV_OK;
}

int viv_model_wake_rhs(const viv_model *model, const double wake[4], const double motion[6],
                       double dwake[4])
{
    if (!model)
        return vivp_fail_null(NULL, __func__, "model");
    if (!wake || !motion || !dwake) /* a const handle: viv_last_errmsg() only */
        return vivp_fail(NULL, VIV_EINVAL, "viv_model_wake_rhs: an argument is NULL");
    if (!vivp_all_finite(wake, 4) || !vivp_all_finite(motion, 6))
        return vivp_fail(NULL, VIV_EINVAL, "viv_model_wake_rhs: wake or motion is not finite");
    viv_model_coeffs c;
    vivp_model_coeffs_init(model, &c);
    double cx, cy;
    coupling_terms(&c, motion, &cx, &cy);
    wake_rhs(&c, wake, cx, cy, dwake);
    return VIV_OK;
}

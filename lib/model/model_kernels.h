/* The model's two formulas, fluid force and wake oscillators, as inline
 * kernels on plain numbers.  lib/model (the 2-DOF cylinder) computes both
 * through them and lib/strips its force, so that one strip on a rigid
 * cylinder has the seed's force term for term; the strips' wake is the
 * same equations written in vector lanes (lib/strips/advance.c, stage()),
 * kept equal by test_strips (start_force_is_the_models_force and the
 * Newmark equivalence with viv_response_compute). */
#ifndef VIV_MODEL_KERNELS_H
#define VIV_MODEL_KERNELS_H

#include <math.h>

/* Lift and drag coefficients, then the force per unit length along and
 * across the relative velocity (U - x', -y'):
 *   half_rho_d = rho D / 2, cl0_half = CL0 / 2, cdfl_half = CDfl / 2,
 *   out = (C_L, C_D, F_x, F_y). */
static inline void model_fluid_force(double half_rho_d, double cl0_half, double cd0, double k,
                                     double cdfl_half, double U, double xd, double yd, double w,
                                     double q, double out[4])
{
    double ux = U - xd;
    double ur = sqrt(ux * ux + yd * yd);
    double cl = cl0_half * q;
    double cd = cd0 * (1.0 + k * q * q) + cdfl_half * w;
    double a = half_rho_d * ur;
    out[0] = cl;
    out[1] = cd;
    out[2] = a * (cd * ux + cl * yd);
    out[3] = a * (cl * ux - cd * yd);
}

/* Wake oscillators (3)-(4) of model.md driven by the coupling terms
 * cx, cy: ex2w = 2 ex W, four_w2 = 4 W^2, eyw = ey W, omega2 = W^2,
 * ax_d = Ax / D, ay_d = Ay / D. */
static inline void model_wake_rhs(double ex2w, double four_w2, double eyw, double omega2,
                                  double ax_d, double ay_d, const double wake[4], double cx,
                                  double cy, double dwake[4])
{
    double w = wake[0], wd = wake[1], q = wake[2], qd = wake[3];
    dwake[0] = wd;
    dwake[1] = -ex2w * (w * w - 1.0) * wd - four_w2 * w + ax_d * cx;
    dwake[2] = qd;
    dwake[3] = -eyw * (q * q - 1.0) * qd - omega2 * q + ay_d * cy;
}

#endif

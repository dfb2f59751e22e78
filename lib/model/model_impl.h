/* The model handle's layout, shared by the model's sources and the
 * response (which reads parameters on its hot path). */
#ifndef VIV_MODEL_INTERNAL_H
#define VIV_MODEL_INTERNAL_H

#include "common/internal.h"
#include "viv/model.h"

/* Parameter indices, in the order of the public table. */
enum {
    P_D, P_RHO, P_MS, P_MA, P_RS, P_H, P_ST, P_CL0, P_CD0, P_CDFL, P_AX, P_AY, P_EX, P_EY, P_K,
    P_COUNT
};

struct viv_model {
    double p[P_COUNT];
    int coupling;
    double ur;
    double s0[VIV_MODEL_NSTATE];
    char err[VIV_ERRMSG_SIZE];
};

/* Constants of the right-hand side, derived once per run from a model. */
typedef struct {
    double inv_m, rs, h;        /* structure */
    double half_rho_d, U;       /* fluid force */
    double cl0_half, cd0, k, cdfl_half;
    double omega, omega2;       /* shedding frequency W and W^2 */
    double ex2w, eyw, four_w2;  /* wake damping and stiffness */
    double ax_d, ay_d;          /* coupling gains A / D */
    int coupling;
} viv_model_coeffs;

void vivp_model_coeffs_init(const viv_model *m, viv_model_coeffs *c);
void vivp_model_coeffs_rhs(const viv_model_coeffs *c, const double *s, double *ds);
double vivp_model_natural_frequency(const viv_model *m);

/* Shared by viv_model_set and the parameter file reader: 0 and the
 * parameter's index, or VIV_EINVAL with a message (into err) naming the
 * parameter and its valid range. */
int vivp_model_check_param(const char *name, double value, int *index, char *err);

#endif

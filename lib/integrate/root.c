/* Bracketed root finding on a step's dense output, by the Illinois method:
 * regula falsi that halves the value kept at a stale end, so that both
 * ends move and convergence stays superlinear. */
#include <math.h>

#include "integrator_impl.h"

double vivp_root_illinois(viv_root_fn f, void *ctx, double a, double fa, double b, double fb,
                         double tol)
{
    int side = 0;
    for (int iter = 0; iter < 200 && fabs(b - a) > tol; iter++) {
        double c = (a * fb - b * fa) / (fb - fa);
        if (!(c > fmin(a, b) && c < fmax(a, b)))
            c = 0.5 * (a + b);
        double fc = f(c, ctx);
        if (!vivp_finite(fc))
            break;
        if (fc == 0)
            return c;
        if ((fc > 0) == (fb > 0)) {
            b = c;
            fb = fc;
            if (side == 1)
                fa *= 0.5;
            side = 1;
        } else {
            a = c;
            fa = fc;
            if (side == -1)
                fb *= 0.5;
            side = -1;
        }
    }
    return b;
}

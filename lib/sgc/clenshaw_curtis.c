/* The nested 1-D node numbering shared by both rules, and the nested
 * Clenshaw-Curtis rule: nodes cos(pi k / 2^l) and their exact weights. */
#include <math.h>

#include "sgc_impl.h"

int vivp_sgc_level_of(uint32_t j)
{
    if (j == 0)
        return 0;
    int l = 1;
    for (uint32_t r = j - 1; r > 1; r >>= 1)
        l++;
    return l;
}

uint32_t vivp_sgc_level_size(int level) { return level == 0 ? 1u : (1u << level) + 1u; }

uint32_t vivp_sgc_level_new(int level) { return level == 0 ? 1u : level == 1 ? 2u : 1u << (level - 1); }

uint32_t vivp_sgc_level_first(int level) { return level == 0 ? 0u : vivp_sgc_level_size(level - 1); }

/* Position k of node j among the 2^level + 1 nodes cos(pi k / 2^level). */
uint32_t vivp_sgc_cc_position(uint32_t j, int level)
{
    uint32_t n = 1u << level;
    if (j == 0)
        return n / 2;
    if (j <= 2)
        return j == 1 ? 0 : n;
    int lj = vivp_sgc_level_of(j);
    uint32_t i = j - vivp_sgc_level_first(lj);
    return (2 * i + 1) << (level - lj);
}

double vivp_sgc_cc_node(uint32_t j)
{
    if (j == 0)
        return 0.0;
    int l = vivp_sgc_level_of(j);
    double x = cos(VIV_PI * vivp_sgc_cc_position(j, l) / (double)(1u << l));
    return fabs(x) < 1e-15 ? 0.0 : x;
}

/* Clenshaw-Curtis weights on N + 1 = 2^l + 1 Chebyshev extreme points
 * (Trefethen, Spectral Methods in MATLAB, clencurt; Waldvogel, BIT 46,
 * 2006): w_k = c_k / N (1 - sum_{s=1}^{N/2} b_s cos(2 s k pi / N) /
 * (4 s^2 - 1)), c_k = 1 at the ends and 2 inside, b_s = 1 at s = N/2 and 2
 * below; halved for the mean. */
void vivp_sgc_cc_weights(int level, double *w)
{
    if (level == 0) {
        w[0] = 1.0;
        return;
    }
    uint32_t n = 1u << level, m = n + 1;
    for (uint32_t j = 0; j < m; j++) {
        uint32_t k = vivp_sgc_cc_position(j, level);
        double sum = 0;
        for (uint32_t s = 1; s <= n / 2; s++) {
            double b = s == n / 2 ? 1.0 : 2.0;
            sum += b * cos(2.0 * VIV_PI * s * k / n) / (4.0 * s * s - 1.0);
        }
        double c = (k == 0 || k == n) ? 1.0 : 2.0;
        w[j] = 0.5 * c / n * (1.0 - sum);
    }
}

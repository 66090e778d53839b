/* ujoint.c — universal-joint pair (seed 000 eq. 14). */
#include <math.h>

#include "ujoint.h"

double sl_ujoint_output_angle(double theta_in, double tilt)
{
    /* tan(θ_out − θ_in) = sinθ cosθ (1 − cosφ) / (cosφ cos²θ + sin²θ); the denominator is
     * positive for |φ| < 90°, so the difference stays in (−π/2, π/2) and is continuous. */
    double c = cos(tilt), s = sin(theta_in), k = cos(theta_in);
    return theta_in + atan2(s * k * (1.0 - c), c * k * k + s * s);
}

double sl_ujoint_torque_ratio(double theta_in, double tilt)
{
    double c = cos(tilt), s = sin(theta_in), k = cos(theta_in);
    return (s * s + c * c * k * k) / c; /* eq. 14, one factor */
}

/* One joint at input angle θ (sin s, cos k) and tilt cosine c: its output angle and torque
 * ratio from one set of trigonometric values. */
static double joint(double theta, double s, double k, double c, double *ratio)
{
    double q = c * k * k + s * s;
    *ratio = (s * s + c * c * k * k) / c; /* eq. 14, one factor */
    return theta + atan2(s * k * (1.0 - c), q);
}

void sl_ujoint_eval(const sl_ujoint_pair *uj, double theta_c, sl_ujoint_state *out)
{
    double g1, g2;
    double b = joint(theta_c, sin(theta_c), cos(theta_c), cos(uj->tilt_ca_rad), &g1);
    out->theta_b = b + uj->phase_ab_rad; /* eq. 14 */
    out->theta_u = joint(out->theta_b, sin(out->theta_b), cos(out->theta_b),
                         cos(uj->tilt_bu_rad), &g2); /* eq. 14 */
    out->ratio = g2 * g1; /* eq. 14 */
}

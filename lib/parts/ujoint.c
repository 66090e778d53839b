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

void sl_ujoint_eval(const sl_ujoint_pair *uj, double theta_c, sl_ujoint_state *out)
{
    out->theta_b = sl_ujoint_output_angle(theta_c, uj->tilt_ca_rad) + uj->phase_ab_rad; /* eq. 14 */
    out->theta_u = sl_ujoint_output_angle(out->theta_b, uj->tilt_bu_rad);               /* eq. 14 */
    out->ratio = sl_ujoint_torque_ratio(out->theta_b, uj->tilt_bu_rad) *
                 sl_ujoint_torque_ratio(theta_c, uj->tilt_ca_rad); /* eq. 14 */
}

/* tyre_pull.c — tyre pulling forces (seed 000 eq. 1–9) and pull geometry (eq. 3, 21). */
#include <math.h>

#include "tyre_pull.h"

double sl_bank_force(double mass_kg, double bank_rad)
{
    return mass_kg * SL_GRAVITY * sin(bank_rad); /* eq. 1 */
}

double sl_bank_radius(double speed_m_s, double bank_rad)
{
    double t = tan(bank_rad);
    if (t == 0)
        return INFINITY;
    return speed_m_s * speed_m_s / (SL_GRAVITY * t); /* eq. 2 */
}

double sl_pull_distance(double distance_m, double kappa_per_m)
{
    double lk = distance_m * kappa_per_m;
    return distance_m * lk / (1.0 + sqrt(1.0 + lk * lk)); /* eq. 3 / 21, rationalised */
}

double sl_plysteer_force(double f_cw_n, double f_ccw_n)
{
    return 0.5 * (f_cw_n - f_ccw_n); /* eq. 4 */
}

double sl_lift_moment(double fzl_n, double fzr_n, double d_kp_m, double d_m, double trail_m,
                      double caster_rad, double kingpin_rad, double delta_rad)
{
    return (fzl_n - fzr_n) * (d_kp_m * sin(caster_rad) + trail_m * sin(kingpin_rad)) *
               cos(delta_rad) -
           (fzl_n + fzr_n) * (d_m * sin(kingpin_rad) - trail_m * sin(caster_rad)) *
               sin(delta_rad); /* eq. 5 (SAE signs; trail terms of 001 eq. 1 when ξ > 0) */
}

double sl_lift_force(double lift_moment_nm, double pneumatic_trail_m)
{
    /* eq. 6, with the sign of eq. 19: positive hinders a pull to the right */
    return -lift_moment_nm / (2.0 * pneumatic_trail_m);
}

double sl_brush_lateral_force(double c_alpha_n_per_rad, double mu, double fz_n, double alpha_rad)
{
    double limit = mu * fz_n;
    if (!(limit > 0))
        return 0.0;
    double sigma = tan(alpha_rad);
    double theta = c_alpha_n_per_rad / (3.0 * limit);
    double u = theta * fabs(sigma);
    double f = limit;
    if (u < 1.0) {
        double xs = 1.0 - u; /* x_s / 2a */
        f = limit * (1.0 - xs * xs * xs); /* eq. 7 */
    }
    return sigma < 0 ? -f : f;
}

double sl_camber_force(double cc_per_rad, double fzl_n, double fzr_n, double gamma_rad)
{
    return cc_per_rad * (fzl_n + fzr_n) * gamma_rad; /* eq. 8 */
}

void sl_bank_axle_loads(double axle_mass_kg, double total_mass_kg, double bank_rad,
                        double cg_height_m, double track_m, double *fz_uphill_n,
                        double *fz_downhill_n)
{
    double share = axle_mass_kg / total_mass_kg;
    double base = 0.5 * axle_mass_kg * SL_GRAVITY * cos(bank_rad);
    double transfer = share * total_mass_kg * SL_GRAVITY * sin(bank_rad) * cg_height_m / track_m;
    *fz_uphill_n = base - transfer;
    *fz_downhill_n = base + transfer;
}

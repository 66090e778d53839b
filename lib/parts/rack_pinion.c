/* rack_pinion.c — rack and pinion (seed 000 eq. 13; seed 001 eq. 8). */
#include <math.h>

#include "rack_pinion.h"

double sl_rack_accel(const sl_rack *r, double x_r, double v_r, double theta_u, double omega_u,
                     double t_u, double f_friction)
{
    double x_u = r->pinion_radius_m * theta_u; /* eq. 13: x_U = R_pn θ_U */
    double v_u = r->pinion_radius_m * omega_u;
    double rhs = t_u / r->pinion_radius_m - f_friction - r->damping_n_s_per_m * (v_r - v_u) -
                 r->stiffness_n_per_m * (x_r - x_u); /* eq. 13 */
    return rhs / r->mass_kg;
}

double sl_rack_spring_force(const sl_rack *r, double x_r, double theta_u)
{
    return r->stiffness_n_per_m * (r->pinion_radius_m * theta_u - x_r); /* eq. 13: F_R */
}

double sl_rack_force(double tierod_lh_n, double tierod_rh_n, double f_friction)
{
    return tierod_lh_n + tierod_rh_n - f_friction; /* 001 eq. 8 */
}

double sl_pinion_torque(double rack_force_n, double pinion_radius_m)
{
    return rack_force_n * pinion_radius_m;
}

double sl_stick_residual(double applied, double limit)
{
    double m = fabs(applied) - limit;
    if (!(m > 0))
        return 0.0;
    return applied > 0 ? m : -m;
}

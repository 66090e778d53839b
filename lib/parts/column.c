/* column.c — C-EPS column with ARS friction (seed 000 eq. 15–16; seed 001 eq. 9). */
#include <math.h>

#include "column.h"
#include "rack_pinion.h"

#define PI 3.14159265358979323846

static double sgn(double v) { return (v > 0) - (v < 0); }

double sl_column_coulomb_torque(const sl_column *c)
{
    return c->coulomb_nm_per_n_per_m * c->ars_stiffness_n_per_m; /* eq. 15: T_CF = C K_ARS */
}

double sl_column_viscous_torque(const sl_column *c, double steer_rate)
{
    double r = fabs(steer_rate);
    if (r == 0 || c->visc_a == 0)
        return 0.0;
    return c->visc_a * pow(r, c->visc_b); /* eq. 15: T_VF */
}

double sl_column_friction_torque(const sl_column *c, double steer_rate)
{
    return sl_column_coulomb_torque(c) + sl_column_viscous_torque(c, steer_rate); /* T_TF */
}

double sl_column_accel(const sl_column *c, double theta_c, double omega_c, double theta_s,
                       double omega_s, double t_in)
{
    double rhs = t_in - sl_column_friction_torque(c, omega_s) * sgn(omega_s) -
                 c->damping_nm_s_per_rad * (omega_c - omega_s) -
                 c->stiffness_nm_per_rad * (theta_c - theta_s); /* eq. 15 */
    return rhs / c->inertia_kg_m2;
}

double sl_column_torque(const sl_column *c, double theta_s, double theta_c)
{
    return c->stiffness_nm_per_rad * (theta_s - theta_c); /* eq. 15: T_C */
}

double sl_tyre_friction_force(double t_tf, double uj_ratio, double pinion_radius_m,
                              double rack_friction_n, double cos_theta1, double cos_theta2)
{
    return (t_tf * uj_ratio / pinion_radius_m + rack_friction_n) * cos_theta1 *
           cos_theta2; /* eq. 16 */
}

double sl_sw_restoring_torque(double rack_force_n, double rack_m_per_rev, double efficiency,
                              double m_fric)
{
    return rack_force_n * rack_m_per_rev / (2.0 * PI) * efficiency - m_fric; /* 001 eq. 9 */
}

void sl_upper_chain_eval(const sl_ujoint_pair *uj, const sl_column *col, double pinion_radius_m,
                         double efficiency, double rack_force_n, double theta_sw,
                         double steer_rate, sl_upper_chain *out)
{
    sl_ujoint_state ujs;
    sl_ujoint_eval(uj, theta_sw, &ujs); /* eq. 14 */
    sl_upper_chain_at(&ujs, col, pinion_radius_m, efficiency, rack_force_n, steer_rate, out);
}

void sl_upper_chain_at(const sl_ujoint_state *ujs, const sl_column *col, double pinion_radius_m,
                       double efficiency, double rack_force_n, double steer_rate,
                       sl_upper_chain *out)
{
    out->uj = *ujs;
    out->uj_ratio = ujs->ratio;
    /* 001 eq. 9 with i_rack = 2π R_pn: F i / 2π = F R_pn. */
    out->pinion_nm = sl_sw_restoring_torque(rack_force_n, 2.0 * PI * pinion_radius_m,
                                            efficiency, 0.0);
    out->column_nm = out->pinion_nm / out->uj_ratio; /* eq. 14: T_U = ratio · T_C */
    out->sw_nm = sl_stick_residual(out->column_nm, sl_column_friction_torque(col, steer_rate));
}

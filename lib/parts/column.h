/* column.h — private: the C-EPS steering column with anti-rattle-spring (ARS) friction
 * (seed 000 §3.4–3.5, eq. 15–16), the steering-wheel restoring torque (seed 001 eq. 9), and the
 * composition pinion → universal joints → column → steering wheel.
 *
 * Units SI: angles rad, rates rad/s, torques N·m, ARS stiffness N/m (the tables speak N/mm).
 *
 * Eq. 15 as printed is garbled (dots and signs lost in typesetting); the reading implemented:
 *   J_C θ̈_C + B_C(θ̇_C − θ̇_S) + K_C(θ_C − θ_S) = T_in − T_TF·sgn(θ̇_S),
 *   T_CF = C·K_ARS,  T_VF = a·|θ̇_S|^b,  T_TF = T_CF + T_VF,  T_C = K_C(θ_S − θ_C),
 * where T_in is the torque driving the column body from the assist/wheel side. The paper says
 * the viscous part is "an exponential equation of the steering rate" with coefficients a, b and
 * prints T_VF = a·θ̇_S; a power law a|θ̇|^b (b = 1: the printed linear form) is used. */
#ifndef SL_PARTS_COLUMN_H
#define SL_PARTS_COLUMN_H

#include "ujoint.h"

/* Column of eq. 15:
 *   inertia_kg_m2            J_C
 *   damping_nm_s_per_rad     B_C
 *   stiffness_nm_per_rad     K_C (torsion bar)
 *   coulomb_nm_per_n_per_m   C: Coulomb torque per unit ARS stiffness (T_CF = C K_ARS)
 *   ars_stiffness_n_per_m    K_ARS
 *   visc_a, visc_b           T_VF = a |θ̇_S|^b (a in N·m/(rad/s)^b, b > 0) */
typedef struct sl_column {
    double inertia_kg_m2;
    double damping_nm_s_per_rad;
    double stiffness_nm_per_rad;
    double coulomb_nm_per_n_per_m;
    double ars_stiffness_n_per_m;
    double visc_a, visc_b;
} sl_column;

/* T_CF = C K_ARS (eq. 15). */
double sl_column_coulomb_torque(const sl_column *c);
/* T_VF = a |rate|^b (eq. 15), >= 0. */
double sl_column_viscous_torque(const sl_column *c, double steer_rate);
/* T_TF = T_CF + T_VF (eq. 15), the magnitude of the column friction at this steering rate. */
double sl_column_friction_torque(const sl_column *c, double steer_rate);
/* θ̈_C from eq. 15 (reading above); the friction acts with sgn(θ̇_S) (0 at rest). */
double sl_column_accel(const sl_column *c, double theta_c, double omega_c, double theta_s,
                       double omega_s, double t_in);
/* T_C = K_C (θ_S − θ_C) (eq. 15). */
double sl_column_torque(const sl_column *c, double theta_s, double theta_c);

/* Eq. 16: friction of the steering system carried to the tyres,
 *   F_fric = (T_TF · ratio_UJ / R_pn + F_F) · cos θ1 · cos θ2. */
double sl_tyre_friction_force(double t_tf, double uj_ratio, double pinion_radius_m,
                              double rack_friction_n, double cos_theta1, double cos_theta2);

/* 001 eq. 9: steering-wheel restoring torque
 *   M_SW = F_rack · i_rack · (1 rev / 2π rad) · η − M_fric,
 * i_rack the rack travel per pinion revolution (m/rev), η the gear efficiency (1 in the paper's
 * ideal case), m_fric the column friction torque (the caller gives its signed value). */
double sl_sw_restoring_torque(double rack_force_n, double rack_m_per_rev, double efficiency,
                              double m_fric);

/* The static upper chain for one steering-wheel angle: the torque a rack force leaves at the
 * steering wheel, through pinion, universal joints and column, with friction treated as
 * quasi-static stick (000 §3.5):
 *   pinion_nm        F_rack R_pn η                        (001 eq. 9 without friction)
 *   column_nm        pinion torque reflected to the column, / ratio_UJ (eq. 14: T_U = r T_C)
 *   sw_nm            column torque less the column friction T_TF (stick residual; 001 eq. 9)
 *   uj_ratio         T_U/T_C at this angle (eq. 14) */
typedef struct sl_upper_chain {
    double pinion_nm, column_nm, sw_nm, uj_ratio;
    sl_ujoint_state uj;
} sl_upper_chain;

void sl_upper_chain_eval(const sl_ujoint_pair *uj, const sl_column *col, double pinion_radius_m,
                         double efficiency, double rack_force_n, double theta_sw,
                         double steer_rate, sl_upper_chain *out);

/* The same with the UJ state already evaluated (sl_ujoint_eval at this angle), for callers that
 * pass several rack forces through one steering-wheel angle. */
void sl_upper_chain_at(const sl_ujoint_state *ujs, const sl_column *col, double pinion_radius_m,
                       double efficiency, double rack_force_n, double steer_rate,
                       sl_upper_chain *out);

#endif

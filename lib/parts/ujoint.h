/* ujoint.h — private: the pair of universal (Cardan) joints of the intermediate shaft
 * (seed 000 §3.3, eq. 14).
 *
 * Angles in rad. θ_C is the column (input) angle, θ_B the intermediate-bar angle, θ_U the
 * pinion-side (output) angle; φ_CA the tilt between column and intermediate bar, φ_BU between
 * intermediate bar and pinion shaft, φ_AB the phase of the second yoke pair. Eq. 14:
 *   θ_B = atan(tan θ_C / cos φ_CA) + φ_AB,   θ_U = atan(tan θ_B / cos φ_BU),
 *   T_U = g(θ_B, φ_BU) · g(θ_C, φ_CA) · T_C,  g(θ, φ) = (sin²θ + cos²φ cos²θ) / cos φ,
 * with g the torque ratio of one joint at input angle θ (the inverse of its speed ratio).
 * The atan branches are continued over whole revolutions (the output follows the input), so a
 * sweep over ±1 turn is smooth. Two equal tilts with φ_AB = 90° cancel the fluctuation: the
 * second joint's g is then exactly 1/g of the first (the test checks this). Friction is
 * neglected, as in the paper. */
#ifndef SL_PARTS_UJOINT_H
#define SL_PARTS_UJOINT_H

typedef struct sl_ujoint_pair {
    double tilt_ca_rad; /* φ_CA, |φ| < 90° */
    double tilt_bu_rad; /* φ_BU, |φ| < 90° */
    double phase_ab_rad; /* φ_AB */
} sl_ujoint_pair;

typedef struct sl_ujoint_state {
    double theta_b;  /* intermediate-bar angle, rad */
    double theta_u;  /* pinion-side angle, rad */
    double ratio;    /* T_U / T_C (also dθ_C/dθ_U) */
} sl_ujoint_state;

/* Output angle of one Cardan joint: atan(tan θ / cos φ), continued over revolutions. */
double sl_ujoint_output_angle(double theta_in, double tilt);

/* Torque ratio of one joint, g(θ, φ) above. */
double sl_ujoint_torque_ratio(double theta_in, double tilt);

/* Eq. 14 for the pair at column angle theta_c. */
void sl_ujoint_eval(const sl_ujoint_pair *uj, double theta_c, sl_ujoint_state *out);

#endif

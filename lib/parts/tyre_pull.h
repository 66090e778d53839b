/* tyre_pull.h — private: the tyre pulling forces of seed 000 §2 (eq. 1–9) and the pull
 * geometry of §2.1/§4.2 (eq. 3, 20–22) in a form that does not cancel for large radii.
 *
 * Units SI: N, m, rad, kg, m/s. Sign convention: a positive lateral force points towards the
 * pull (down the bank); eq. 19 adds plysteer and subtracts the hindering terms. */
#ifndef SL_PARTS_TYRE_PULL_H
#define SL_PARTS_TYRE_PULL_H

#define SL_GRAVITY 9.80665

/* Eq. 1: the bank's driving force M g sin θ_BA. */
double sl_bank_force(double mass_kg, double bank_rad);

/* Eq. 2: pure-bank turning radius V² / (g tan θ_BA); +Inf at zero bank. */
double sl_bank_radius(double speed_m_s, double bank_rad);

/* Eq. 3 / 21: pull distance after moving distance L on a circle of curvature kappa = 1/r,
 *   d = sqrt(L² + r²) − r = L² κ / (1 + sqrt(1 + (L κ)²)),
 * the right-hand form being exact and free of cancellation for large r; κ = 0 gives 0 and a
 * negative κ (pull the other way) a negative d. */
double sl_pull_distance(double distance_m, double kappa_per_m);

/* Eq. 4: plysteer force of one tyre from the two rolling directions, (F_cw − F_ccw) / 2. */
double sl_plysteer_force(double f_cw_n, double f_ccw_n);

/* Eq. 5: lifting moment of caster and kingpin of the front pair, read in SAE signs (the sign
 * seed 001 eq. 13 has, derived in lib/models/returnability.md): moments about the kingpin axes
 * and the tyre turning angle δ both positive to the right (clockwise seen from above),
 *   M_lift = (F_zl − F_zr)(d_kp sin ν + ξ sin λ) cos δ − (F_zl + F_zr)(d sin λ − ξ sin ν) sin δ.
 * Each wheel's vertical load turns it toward toe-in (the left wheel to the right, the right
 * wheel to the left), so the first term is a right-steer moment when the left wheel is the
 * heavier and a left-steer one when the right wheel is; the second is the kingpin lift that
 * turns a steered pair back. ξ is the caster trail (contact point behind the axis' ground
 * point): ξ = 0 gives eq. 5 exactly as printed; ξ > 0 adds the trail terms of the exact
 * projection (001 eq. 1), ξ sin λ beside d_kp sin ν and ξ sin ν beside d sin λ. */
double sl_lift_moment(double fzl_n, double fzr_n, double d_kp_m, double d_m, double trail_m,
                      double caster_rad, double kingpin_rad, double delta_rad);

/* Eq. 6: the lifting force of eq. 19, which eq. 19 subtracts from the forces towards a pull to
 * the right: −M_lift / (2 t_p). A moment to the right (positive M_lift) steers with the pull,
 * so it enters eq. 19 as a negative hindering force; t_p the pneumatic trail (> 0). */
double sl_lift_force(double lift_moment_nm, double pneumatic_trail_m);

/* Eq. 7 (Rajamani's brush tyre with a parabolic pressure distribution): lateral force at slip
 * angle alpha. The paper's constants are expressed through the cornering stiffness C_α and the
 * friction limit μ F_z: with θ = C_α / (3 μ F_z) and σ = tan α, sliding starts at
 * x_s = 2a (1 − θ|σ|) and F_y = μ F_z [1 − (x_s/2a)³] sgn σ (full sliding μ F_z beyond). The
 * small-slip slope is C_α (the test checks it). */
double sl_brush_lateral_force(double c_alpha_n_per_rad, double mu, double fz_n, double alpha_rad);

/* Eq. 8: camber thrust C_C (F_zl + F_zr) γ. */
double sl_camber_force(double cc_per_rad, double fzl_n, double fzr_n, double gamma_rad);

/* Lateral load transfer on the bank for one axle: the downhill (pull-side) wheel gains and the
 * uphill wheel loses share·M g sin θ h / T each (moment balance about the axle's track centre).
 * Writes the wheel loads of the axle carrying `axle_mass_kg` (F_zl uphill, F_zr downhill). */
void sl_bank_axle_loads(double axle_mass_kg, double total_mass_kg, double bank_rad,
                        double cg_height_m, double track_m, double *fz_uphill_n,
                        double *fz_downhill_n);

#endif

/* rack_pinion.h — private: rack-and-pinion gear with yoke (plunger) Coulomb friction
 * (seed 000 §3.2 eq. 13; seed 001 eq. 8).
 *
 * Units SI: rack displacement m (positive along the rack unit of linkage.h), pinion angle rad.
 * Friction enters as a force the caller evaluates (a friction law of friction.h in a
 * time-domain model, or the static stick/slip helper below in an algebraic one). */
#ifndef SL_PARTS_RACK_PINION_H
#define SL_PARTS_RACK_PINION_H

/* Rack of 000 eq. 13:
 *   mass_kg            M_R
 *   damping_n_s_per_m  B_R
 *   stiffness_n_per_m  K_R (rack/pinion mesh and housing compliance)
 *   pinion_radius_m    R_pn (rack travel per pinion revolution is 2π R_pn) */
typedef struct sl_rack {
    double mass_kg;
    double damping_n_s_per_m;
    double stiffness_n_per_m;
    double pinion_radius_m;
} sl_rack;

/* 000 eq. 13: rack acceleration ẍ_R from
 *   M_R ẍ_R + B_R(ẋ_R − ẋ_U) + K_R(x_R − x_U) = T_U/R_pn − F_friction,   x_U = R_pn θ_U,
 * where f_friction is the signed friction force already evaluated by the caller (the paper's
 * F_F·sgn(ẋ_U)). */
double sl_rack_accel(const sl_rack *r, double x_r, double v_r, double theta_u, double omega_u,
                     double t_u, double f_friction);

/* 000 eq. 13: rack force F_R = K_R (x_U − x_R). */
double sl_rack_spring_force(const sl_rack *r, double x_r, double theta_u);

/* 001 eq. 8: rack force from the two sides' tie-rod components along the rack, less friction
 * (f_friction signed by the caller, or see sl_stick_residual). */
double sl_rack_force(double tierod_lh_n, double tierod_rh_n, double f_friction);

/* Pinion torque of a rack force, T = F R_pn (ideal gear). */
double sl_pinion_torque(double rack_force_n, double pinion_radius_m);

/* What a static Coulomb element passes on: an applied load `applied` against a friction limit
 * `limit` >= 0 leaves sgn(applied)·max(0, |applied| − limit). Friction can only hold, never
 * push back: an applied load below the limit gives exactly 0 (no NaN, no sign flip). Used for
 * the quasi-static friction of 000 §3.5 ("static process rather than a dynamic process"). */
double sl_stick_residual(double applied, double limit);

#endif

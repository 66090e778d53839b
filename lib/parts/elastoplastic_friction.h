/* elastoplastic_friction.h — the compliant stick-slip friction element: a spring in series with
 * a stick/slip element (Ayglon, Jalili & Haque, §Steering Subsystem and Appendix A: K_c between
 * rack and housing, K_c2 between steering shaft and chassis), written as the single-state
 * elasto-plastic law of Dupont, Hayward, Armstrong & Altpeter (IEEE TAC 47(5), 2002).
 *
 * State z is the deflection of the series spring (m, or rad for a rotary element); v is the
 * relative sliding velocity of the two faces. The element transmits
 *     f = k z + c ż                                              (spring in series, damping c)
 *     ż = v − α(z, v) |v| z / z_ss,        z_ss = f_slip / k     (the deflection while slipping)
 *     α = 0                                   when v and z have opposite signs (unloading), or
 *                                             |z| <= z_ba = r_ba z_ss (the elastic range)
 *     α = ½ + ½ sin(π (|z| − (z_ss + z_ba)/2) / (z_ss − z_ba))    for z_ba < |z| < z_ss
 *     α = 1                                   for |z| >= z_ss
 * So below the breakaway force k z_ba the faces do not slide at all — the motion is purely
 * elastic, without the drift of Dahl/LuGre and without a Coulomb switch — between k z_ba and
 * f_slip the element yields smoothly, and in steady sliding it carries ±f_slip. ż is
 * continuous in v (it vanishes with v), so an integrator sees no discontinuity in the state
 * derivative, only in its slope.
 *
 * This is a different law from lib/parts/friction.h (tanh, Coulomb, Dahl, LuGre). Units are the
 * caller's: N, m, N/m for a linear element; N·m, rad, N·m/rad for a rotary one. */
#ifndef SL_PARTS_ELASTOPLASTIC_FRICTION_H
#define SL_PARTS_ELASTOPLASTIC_FRICTION_H

/* Column by column:
 *   stiffness        k, the compliance spring in series with the slip element (> 0)
 *   slip_force       f_slip, the force carried in steady sliding (> 0)
 *   breakaway_ratio  r_ba = z_ba / z_ss in [0, 1): the fraction of f_slip below which the
 *                    element is purely elastic
 *   damping          c, viscous damping of the series spring (>= 0)
 *   dahl             0: the elasto-plastic law above; 1: α ≡ 1, which is Dahl's model with
 *                    exponent 1 (dF/dx = σ (1 − F/F_c sgn v), σ = k, F_c = f_slip): the
 *                    element yields from the first motion and dissipates while unloading
 *                    (breakaway_ratio unused) — the other reading of "a spring in series with
 *                    a stick/slip element" */
typedef struct sl_ep_friction {
    double stiffness;
    double slip_force;
    double breakaway_ratio;
    double damping;
    int dahl;
} sl_ep_friction;

/* α(z, v) of the law above, in [0, 1]. */
double sl_ep_friction_alpha(const sl_ep_friction *p, double z, double v);

/* ż, the rate of the spring deflection, for deflection z and sliding velocity v. */
double sl_ep_friction_rate(const sl_ep_friction *p, double z, double v);

/* The transmitted force k z + c ż for deflection z and its rate zdot. */
double sl_ep_friction_force(const sl_ep_friction *p, double z, double zdot);

/* The breakaway force k z_ba = r_ba f_slip, below which the element is elastic. */
double sl_ep_friction_breakaway(const sl_ep_friction *p);

#endif

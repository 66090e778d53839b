/* return_moments.h — private: the kingpin-axis geometry of a knuckle that has turned, for the
 * low-speed return test of seed 001 (Kim et al., "Sensitivity Analysis of Steering Wheel
 * Return-ability at Low Speed").
 *
 * Why this file exists next to kingpin.{c,h} and linkage.{c,h} (helper "pull"): those parts
 * evaluate eq. 1–8 for ONE configuration whose points the caller gives. The return test needs
 * the same projections at every steering angle along the way back to centre, so it needs three
 * things they do not offer: the rotation of knuckle-fixed points and directions about the
 * kingpin axis (Rodrigues), the closure of the tie rod (the knuckle angle that a rack travel
 * imposes, and its derivative), and the contact point of a cambered wheel, which moves with
 * the knuckle. Eq. 13's closed form (and the caster-trail term it lacks) is here too, so the
 * tests can compare it with the exact projection. Everything uses kingpin.h's vectors, frame
 * (x forward, y left, z up, SI) and axis type; moments about +n_KP (upward) are positive for a
 * left (anticlockwise seen from above) rotation of the wheel.
 *
 * Plain functions on caller memory: no globals, no allocation, reentrant. */
#ifndef SL_PARTS_RETURN_MOMENTS_H
#define SL_PARTS_RETURN_MOMENTS_H

#include "kingpin.h"

/* Rotation of a direction v about the axis direction by angle phi (rad, right-handed about
 * +n_KP), by Rodrigues' formula. */
sl_vec3 sl_rm_rotate_dir(const sl_kingpin_axis *axis, sl_vec3 v, double phi);

/* Rotation of a point p about the axis line (through axis->point) by phi. */
sl_vec3 sl_rm_rotate_point(const sl_kingpin_axis *axis, sl_vec3 p, double phi);

/* The same two with cos φ and sin φ given (a right-hand side evaluates them once per side). */
sl_vec3 sl_rm_rotate_dir_cs(const sl_kingpin_axis *axis, sl_vec3 v, double c, double s);
sl_vec3 sl_rm_rotate_point_cs(const sl_kingpin_axis *axis, sl_vec3 p, double c, double s);

/* Tie-rod closure of one side: the knuckle-fixed outer joint T (position t0 at knuckle angle
 * 0) on a rod of fixed length from the inner joint I(x) = i0 + x·rack_unit. Fields (constant
 * once built):
 *   axis         the kingpin axis
 *   a, b, c      Rodrigues decomposition of T − B: T(φ) = B + c + a cos φ + b sin φ
 *   i0, e        inner joint at x = 0 and the unit of rack travel
 *   length       rod length, m
 *   phi0         knuckle angle at x = 0 (the toe setting the rod length was made for) */
typedef struct sl_rm_closure {
    sl_kingpin_axis axis;
    sl_vec3 a, b, c;
    sl_vec3 i0, e;
    double length;
    double phi0;
} sl_rm_closure;

/* Builds the closure so that at rack travel 0 the knuckle sits at angle phi0 (the rod length
 * is |T(phi0) − i0|). Returns 0, or SL_EPARAM when the outer joint lies on the axis or the rod
 * is shorter than 1 mm. */
int sl_rm_closure_init(sl_rm_closure *cl, const sl_kingpin_axis *axis, sl_vec3 t0, sl_vec3 i0,
                       sl_vec3 rack_unit, double phi0, sl_error *err);

/* Knuckle angle phi at rack travel x (m along rack_unit), on the assembly branch that holds
 * phi0 at x = 0, and dphi/dx (rad/m); cs (may be NULL) receives cos φ and sin φ.
 * P cos φ + Q sin φ = S is solved in closed form.
 * Returns 0, or SL_ESOLVER when the rod cannot reach (travel beyond the linkage's dead
 * point). */
int sl_rm_closure_solve(const sl_rm_closure *cl, double x, double *phi, double *dphi_dx,
                        double cs[2]);

/* Outer joint position at knuckle angle phi (or from its cos and sin). */
sl_vec3 sl_rm_closure_outer(const sl_rm_closure *cl, double phi);
sl_vec3 sl_rm_closure_outer_cs(const sl_rm_closure *cl, double c, double s);

/* Lowest point of a disc wheel (centre, spin axis `spin`, any sign, radius r): the contact
 * point R of 001 Fig. 2 for a rigid wheel. */
sl_vec3 sl_rm_disc_contact(sl_vec3 centre, sl_vec3 spin, double r);

/* 001 eq. 13 as printed, SAE signs (positive = a right-steer moment, δ positive to the right):
 *   M_Z = −(F_zl + F_zr) d sinλ sinδ + (F_zl − F_zr) d sinν cosδ. */
double sl_rm_eq13(double fz_lh, double fz_rh, double d, double lambda, double nu,
                  double delta);

/* Eq. 13 for one wheel with its own geometry, extended by the terms the exact projection
 * (eq. 1 with the contact point turning about the kingpin axis) gives to first order in the
 * offsets — the caster trail ξ times the kingpin inclination, and ξ times the caster in the
 * lifting term:
 *   M_side = −F_z (d sinλ − ξ sinν) sinδ + s F_z (d sinν + ξ sinλ) cosδ,
 * s = +1 for LH, −1 for RH, SAE signs as above. With ξ = 0 and the two sides summed this is
 * eq. 13. d, ξ in m (positive: contact patch outboard of and behind the kingpin's ground
 * point). */
double sl_rm_vertical_moment_side(int side, double fz, double d, double trail, double lambda,
                                  double nu, double delta);

#endif

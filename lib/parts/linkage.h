/* linkage.h — private: the lower linkage knuckle arm → tie rod → rack by hard points
 * (Kim & Lee, "Steering Pull Model and Its Sensitivity Analysis" (seed 000) §3.1, eq. 10–12),
 * and the per-side static transmission from contact-patch loads to the rack (seed 001 eq. 1–8).
 *
 * Frame and units as kingpin.h (vehicle axes, SI). The rack slides along `rack_unit` (normally
 * +y); rack forces are signed scalars along that unit.
 *
 * Two transfer ratios are offered because the papers differ:
 *   - equilibrium (001 eq. 7 followed by the projection of eq. 8): F_tierod = M/(r_KP cos θ1),
 *     F_rack = F_tierod cos θ2. This is what static equilibrium and virtual work give (the test
 *     checks M dφ = F_rack dx_rack with a finite rotation of the knuckle).
 *   - as printed in 000 eq. 10–12: |F_R| = M cos θ1 cos θ2 / r_KP (the tie-rod force taken as
 *     the projection of the knuckle-arm force, not the force that balances it). Kept for the
 *     paper's eq. 16 and for comparison; it equals the equilibrium value only when θ1 = 0. */
#ifndef SL_PARTS_LINKAGE_H
#define SL_PARTS_LINKAGE_H

#include "kingpin.h"

/* Linkage of one side, evaluated once per geometry (steering angle):
 *   foot           P_KP: foot of the perpendicular from P3 on the axis (m)
 *   r_kp           |r_KP|, the effective knuckle arm (000 eq. 10), m
 *   t_arm          unit C_KP × (P3 − P_KP)/|P3 − P_KP|: how P3 moves for a rotation about +n_KP
 *   n_tierod       unit (P4 − P3)/|P4 − P3|, outer → inner
 *   cos_theta1     acting angle knuckle arm / tie rod (000 eq. 11), signed
 *   cos_theta2     acting angle tie rod / rack, n_tierod · rack_unit (000 eq. 12), signed
 *   rack_per_nm    rack force along rack_unit per N·m of kingpin moment (equilibrium), 1/m
 *   printed_rack_per_nm  the same from 000 eq. 10–12 as printed, 1/m
 *   travel_per_rad rack travel along rack_unit per rad of wheel rotation about +n_KP, m/rad */
typedef struct sl_linkage_side {
    sl_vec3 foot;
    double r_kp;
    sl_vec3 t_arm;
    sl_vec3 n_tierod;
    double cos_theta1, cos_theta2;
    double rack_per_nm;
    double printed_rack_per_nm;
    double travel_per_rad;
} sl_linkage_side;

/* Evaluates the linkage of one side: axis, outer tie-rod joint p3 (knuckle arm), inner joint
 * p4 (rack end), rack_unit (unit vector of rack travel). Returns 0, or SL_EPARAM when the
 * knuckle arm lies on the axis (r_KP < 1 mm), the tie rod is shorter than 1 mm, or the tie rod
 * is (nearly) perpendicular to the arm's motion or to the rack (|cos| < 1e-3). */
int sl_linkage_eval(const sl_kingpin_axis *axis, sl_vec3 p3, sl_vec3 p4, sl_vec3 rack_unit,
                    sl_linkage_side *out, sl_error *err);

/* One side of the steering chain below the pinion: axis, wheel points, tie-rod joints. Fill it
 * from hard points (sl_chain_side_init) once, evaluate it for any loads. */
typedef struct sl_chain_side {
    int side; /* +1 LH, −1 RH */
    sl_kingpin_axis axis;
    sl_wheel_points wheel;
    sl_linkage_side link;
} sl_chain_side;

/* Hard points of one side (m, vehicle axes): lower ball joint B, strut top mount, wheel centre,
 * contact-patch centre, centre of lateral force, outer and inner tie-rod joints. */
typedef struct sl_side_points {
    sl_vec3 lower_ball_joint, strut_top;
    sl_vec3 wheel_centre, contact, lateral_centre;
    sl_vec3 tierod_outer, tierod_inner;
} sl_side_points;

int sl_chain_side_init(sl_chain_side *s, int side, const sl_side_points *hp, sl_vec3 rack_unit,
                       sl_error *err);

/* The mirror image (y → −y) of an initialised side, for a symmetric car: the same as
 * sl_chain_side_init on the mirrored hard points with the same rack unit ŷ, at a fraction of the
 * cost (the test checks the equality). Scalars keep their values; vectors are mirrored; the
 * arm's motion direction (a cross product) and the signed cosines change sign. */
void sl_chain_side_mirror(const sl_chain_side *s, sl_chain_side *out);

/* Transmission of one side's loads (001 eq. 1–8, no friction):
 *   km           kingpin moments term by term (eq. 1–6)
 *   tierod_n     tie-rod axial force along n_tierod (eq. 7), N
 *   rack_n       its component along the rack, [F_tierod]·n_rack (eq. 8 term), N */
typedef struct sl_side_transmit {
    sl_kingpin_moments km;
    double tierod_n;
    double rack_n;
} sl_side_transmit;

void sl_chain_side_transmit(const sl_chain_side *s, const sl_wheel_loads *loads,
                            sl_side_transmit *out);

#endif

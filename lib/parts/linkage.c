/* linkage.c — knuckle arm → tie rod → rack (seed 000 eq. 10–12; seed 001 eq. 7–8). */
#include "linkage.h"

int sl_linkage_eval(const sl_kingpin_axis *axis, sl_vec3 p3, sl_vec3 p4, sl_vec3 rack_unit,
                    sl_linkage_side *out, sl_error *err)
{
    out->foot = sl_kingpin_foot(axis, p3);
    sl_vec3 arm = sl_v3_sub(p3, out->foot);
    /* eq. 10: |r_KP| = |(P3 − P_KP) × C_KP| / |C_KP|; with P_KP the foot of the perpendicular
     * this is |P3 − P_KP| and the printed |F1| = M_z |C × u| / |r_KP| equals M_z / |r_KP|. */
    out->r_kp = sl_v3_norm(sl_v3_cross(arm, axis->unit));
    if (!(out->r_kp >= 1e-3))
        return sl_error_set(err, SL_EPARAM, "tierod_outer",
                            "knuckle arm is %g mm from the kingpin axis; it must be at least "
                            "1 mm",
                            out->r_kp * 1e3);
    out->t_arm = sl_v3_unit(sl_v3_cross(axis->unit, arm));
    sl_vec3 rod = sl_v3_sub(p4, p3);
    double len = sl_v3_norm(rod);
    if (!(len >= 1e-3))
        return sl_error_set(err, SL_EPARAM, "tierod_inner",
                            "tie rod is %g mm long; it must be at least 1 mm", len * 1e3);
    out->n_tierod = sl_v3_scale(rod, 1.0 / len);
    out->cos_theta1 = sl_v3_dot(out->t_arm, out->n_tierod);  /* eq. 11 */
    out->cos_theta2 = sl_v3_dot(out->n_tierod, rack_unit);   /* eq. 12 */
    if (!(fabs(out->cos_theta1) >= 1e-3) || !(fabs(out->cos_theta2) >= 1e-3))
        return sl_error_set(err, SL_EPARAM, "tierod_inner",
                            "tie rod is perpendicular to the knuckle-arm motion or to the rack "
                            "(cos theta1 = %g, cos theta2 = %g)",
                            out->cos_theta1, out->cos_theta2);
    /* 001 eq. 7 (lever = (r_T × n)·n_KP = r_KP cos θ1) and the projection of eq. 8. */
    out->rack_per_nm = out->cos_theta2 / (out->r_kp * out->cos_theta1);
    /* 000 eq. 10–12 as printed: F2 = |F1| cos θ1, F_R = |F2| cos θ2, |F1| = M / r_KP. */
    out->printed_rack_per_nm = out->cos_theta1 * out->cos_theta2 / out->r_kp;
    /* Kinematics: v_P3 = ω r_KP t_arm; a rigid tie rod keeps (v_P3 − v_P4)·n = 0. */
    out->travel_per_rad = out->r_kp * out->cos_theta1 / out->cos_theta2;
    return 0;
}

int sl_chain_side_init(sl_chain_side *s, int side, const sl_side_points *hp, sl_vec3 rack_unit,
                       sl_error *err)
{
    s->side = side;
    int rc = sl_kingpin_axis_from_points(hp->lower_ball_joint, hp->strut_top, &s->axis, err);
    if (rc != 0)
        return rc;
    s->wheel.wheel_centre = hp->wheel_centre;
    s->wheel.contact = hp->contact;
    s->wheel.lateral_centre = hp->lateral_centre;
    return sl_linkage_eval(&s->axis, hp->tierod_outer, hp->tierod_inner, rack_unit, &s->link,
                           err);
}

void sl_chain_side_transmit(const sl_chain_side *s, const sl_wheel_loads *loads,
                            sl_side_transmit *out)
{
    sl_kingpin_moments_eval(&s->axis, &s->wheel, loads, &out->km);         /* eq. 1–6 */
    out->tierod_n = out->km.total / (s->link.r_kp * s->link.cos_theta1);    /* eq. 7 */
    out->rack_n = out->tierod_n * s->link.cos_theta2;                       /* eq. 8 term */
}

void sl_chain_side_mirror(const sl_chain_side *s, sl_chain_side *out)
{
    out->side = -s->side;
    out->axis.point = sl_v3_mirror(s->axis.point);
    out->axis.unit = sl_v3_mirror(s->axis.unit);
    out->wheel.wheel_centre = sl_v3_mirror(s->wheel.wheel_centre);
    out->wheel.contact = sl_v3_mirror(s->wheel.contact);
    out->wheel.lateral_centre = sl_v3_mirror(s->wheel.lateral_centre);
    out->link = s->link;
    out->link.foot = sl_v3_mirror(s->link.foot);
    out->link.t_arm = sl_v3_scale(sl_v3_mirror(s->link.t_arm), -1.0); /* pseudovector */
    out->link.n_tierod = sl_v3_mirror(s->link.n_tierod);
    out->link.cos_theta1 = -s->link.cos_theta1;
    out->link.cos_theta2 = -s->link.cos_theta2;
}

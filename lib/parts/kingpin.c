/* kingpin.c — kingpin-axis geometry and moment projection (seed 001 §2.1, eq. 1–7).
 * See kingpin.h for the frame and the sign conventions. */
#include "kingpin.h"

int sl_kingpin_axis_from_points(sl_vec3 lower, sl_vec3 upper, sl_kingpin_axis *axis,
                                sl_error *err)
{
    sl_vec3 d = sl_v3_sub(upper, lower);
    double len = sl_v3_norm(d);
    if (!(len >= 1e-3))
        return sl_error_set(err, SL_EPARAM, "kingpin",
                            "kingpin hard points are %g mm apart; they must be at least 1 mm "
                            "apart",
                            len * 1e3);
    sl_vec3 u = sl_v3_scale(d, 1.0 / len);
    if (!(u.z > 0.1))
        return sl_error_set(err, SL_EPARAM, "kingpin",
                            "kingpin axis direction (%g, %g, %g) is not upward: the upper point "
                            "must lie above the lower one",
                            u.x, u.y, u.z);
    axis->point = lower;
    axis->unit = u;
    return 0;
}

sl_kingpin_axis sl_kingpin_axis_from_angles(sl_vec3 ground_point, double nu, double lambda,
                                            int side)
{
    sl_kingpin_axis a;
    a.point = ground_point;
    a.unit = sl_v3_unit(sl_v3(-tan(nu), -(double)side * tan(lambda), 1.0));
    return a;
}

void sl_kingpin_angles(const sl_kingpin_axis *axis, int side, double *nu, double *lambda)
{
    *nu = atan2(-axis->unit.x, axis->unit.z);
    *lambda = atan2(-(double)side * axis->unit.y, axis->unit.z);
}

sl_vec3 sl_kingpin_axis_at_height(const sl_kingpin_axis *axis, double z0)
{
    double s = (z0 - axis->point.z) / axis->unit.z;
    return sl_v3_add(axis->point, sl_v3_scale(axis->unit, s));
}

sl_vec3 sl_kingpin_foot(const sl_kingpin_axis *axis, sl_vec3 p)
{
    double s = sl_v3_dot(sl_v3_sub(p, axis->point), axis->unit);
    return sl_v3_add(axis->point, sl_v3_scale(axis->unit, s));
}

double sl_kingpin_moment(const sl_kingpin_axis *axis, sl_vec3 p, sl_vec3 f)
{
    return sl_v3_dot(sl_v3_cross(sl_v3_sub(p, axis->point), f), axis->unit);
}

void sl_kingpin_moments_eval(const sl_kingpin_axis *axis, const sl_wheel_points *pts,
                             const sl_wheel_loads *f, sl_kingpin_moments *out)
{
    out->z = sl_kingpin_moment(axis, pts->contact, sl_v3(0, 0, f->fz));          /* eq. 1 */
    out->y = sl_kingpin_moment(axis, pts->lateral_centre, sl_v3(0, f->fy, 0));   /* eq. 2 */
    out->x1 = sl_kingpin_moment(axis, pts->wheel_centre, sl_v3(f->fx_drive, 0, 0)); /* eq. 3 */
    out->x2 = sl_kingpin_moment(axis, pts->contact, sl_v3(f->fx_brake, 0, 0));   /* eq. 4 */
    out->align = f->mz * axis->unit.z;                          /* eq. 5: (0,0,Mz) · n_KP */
    out->total = out->z + out->y + out->x1 + out->x2 + out->align;                 /* eq. 6 */
}

int sl_tierod_force(const sl_kingpin_axis *axis, sl_vec3 tierod_outer, sl_vec3 n_tierod,
                    double m_kp, double *force, sl_error *err)
{
    sl_vec3 r_t = sl_v3_sub(tierod_outer, axis->point);
    double lever = sl_v3_dot(sl_v3_cross(r_t, n_tierod), axis->unit); /* eq. 7 denominator */
    if (!(fabs(lever) >= 1e-3))
        return sl_error_set(err, SL_EPARAM, "tierod",
                            "tie-rod lever about the kingpin axis is %g mm; the tie rod must "
                            "pass at least 1 mm from the axis",
                            lever * 1e3);
    *force = m_kp / lever; /* eq. 7 */
    return 0;
}

/* return_moments.c — a turning knuckle about the kingpin axis: rotation, tie-rod closure,
 * disc contact point, and eq. 13 of seed 001 with its caster-trail extension. See
 * return_moments.h for why this sits beside kingpin.c/linkage.c. */
#include <math.h>

#include "return_moments.h"

#define TWO_PI 6.28318530717958647692

sl_vec3 sl_rm_rotate_dir(const sl_kingpin_axis *axis, sl_vec3 v, double phi)
{
    return sl_rm_rotate_dir_cs(axis, v, cos(phi), sin(phi));
}

sl_vec3 sl_rm_rotate_point_cs(const sl_kingpin_axis *axis, sl_vec3 p, double c, double s)
{
    return sl_v3_add(axis->point, sl_rm_rotate_dir_cs(axis, sl_v3_sub(p, axis->point), c, s));
}

sl_vec3 sl_rm_rotate_dir_cs(const sl_kingpin_axis *axis, sl_vec3 v, double c, double s)
{
    /* Rodrigues: v cos φ + (n × v) sin φ + n (n·v)(1 − cos φ). */
    sl_vec3 n = axis->unit;
    sl_vec3 out = sl_v3_scale(v, c);
    out = sl_v3_add(out, sl_v3_scale(sl_v3_cross(n, v), s));
    return sl_v3_add(out, sl_v3_scale(n, sl_v3_dot(n, v) * (1.0 - c)));
}

sl_vec3 sl_rm_rotate_point(const sl_kingpin_axis *axis, sl_vec3 p, double phi)
{
    return sl_v3_add(axis->point, sl_rm_rotate_dir(axis, sl_v3_sub(p, axis->point), phi));
}

sl_vec3 sl_rm_closure_outer(const sl_rm_closure *cl, double phi)
{
    return sl_rm_closure_outer_cs(cl, cos(phi), sin(phi));
}

sl_vec3 sl_rm_closure_outer_cs(const sl_rm_closure *cl, double c, double s)
{
    sl_vec3 p = sl_v3_add(cl->axis.point, cl->c);
    p = sl_v3_add(p, sl_v3_scale(cl->a, c));
    return sl_v3_add(p, sl_v3_scale(cl->b, s));
}

int sl_rm_closure_init(sl_rm_closure *cl, const sl_kingpin_axis *axis, sl_vec3 t0, sl_vec3 i0,
                       sl_vec3 rack_unit, double phi0, sl_error *err)
{
    cl->axis = *axis;
    sl_vec3 r = sl_v3_sub(t0, axis->point);
    cl->c = sl_v3_scale(axis->unit, sl_v3_dot(axis->unit, r));
    cl->a = sl_v3_sub(r, cl->c);
    cl->b = sl_v3_cross(axis->unit, r);
    if (!(sl_v3_norm(cl->a) >= 1e-3))
        return sl_error_set(err, SL_EPARAM, "tie_rod_outer_x_mm",
                            "outer tie-rod joint is %g mm from the kingpin axis; it must be at "
                            "least 1 mm",
                            sl_v3_norm(cl->a) * 1e3);
    cl->i0 = i0;
    cl->e = rack_unit;
    cl->phi0 = phi0;
    cl->length = sl_v3_norm(sl_v3_sub(sl_rm_closure_outer(cl, phi0), i0));
    if (!(cl->length >= 1e-3))
        return sl_error_set(err, SL_EPARAM, "tie_rod_inner_y_mm",
                            "tie rod is %g mm long; it must be at least 1 mm", cl->length * 1e3);
    return 0;
}

int sl_rm_closure_solve(const sl_rm_closure *cl, double x, double *phi, double *dphi_dx,
                        double cs[2])
{
    /* |B + c + a cos φ + b sin φ − I(x)| = L with a ⊥ b, |a| = |b| = ρ:
     * |D|² + ρ² + 2 D·a cos φ + 2 D·b sin φ = L²,  D = B + c − I(x). */
    sl_vec3 ix = sl_v3_add(cl->i0, sl_v3_scale(cl->e, x));
    sl_vec3 d = sl_v3_sub(sl_v3_add(cl->axis.point, cl->c), ix);
    double rho2 = sl_v3_dot(cl->a, cl->a);
    double p = 2.0 * sl_v3_dot(d, cl->a), q = 2.0 * sl_v3_dot(d, cl->b);
    double s = cl->length * cl->length - sl_v3_dot(d, d) - rho2;
    double rr = sqrt(p * p + q * q);
    if (!(rr > 0) || !(fabs(s) <= rr))
        return SL_ESOLVER;
    double base = atan2(q, p), half = acos(s / rr);
    double best = 0, bestdist = INFINITY;
    for (int k = -1; k <= 1; k += 2) {
        double cand = base + k * half;
        /* bring the candidate next to phi0 (the assembled branch) */
        cand -= TWO_PI * floor((cand - cl->phi0) / TWO_PI + 0.5);
        if (fabs(cand - cl->phi0) < bestdist) {
            bestdist = fabs(cand - cl->phi0);
            best = cand;
        }
    }
    *phi = best;
    double c = cos(best), sn = sin(best);
    if (cs) {
        cs[0] = c;
        cs[1] = sn;
    }
    if (dphi_dx) {
        double dfdphi = -p * sn + q * c;
        double dfdx = -2.0 * sl_v3_dot(cl->e, cl->a) * c - 2.0 * sl_v3_dot(cl->e, cl->b) * sn -
                      2.0 * sl_v3_dot(d, cl->e);
        if (!(fabs(dfdphi) > 1e-12))
            return SL_ESOLVER;
        *dphi_dx = -dfdx / dfdphi;
    }
    return 0;
}

sl_vec3 sl_rm_disc_contact(sl_vec3 centre, sl_vec3 spin, double r)
{
    sl_vec3 s = sl_v3_unit(spin);
    sl_vec3 down = sl_v3(0, 0, -1);
    sl_vec3 inplane = sl_v3_sub(down, sl_v3_scale(s, sl_v3_dot(down, s)));
    return sl_v3_add(centre, sl_v3_scale(sl_v3_unit(inplane), r));
}

double sl_rm_eq13(double fz_lh, double fz_rh, double d, double lambda, double nu, double delta)
{
    return -(fz_lh + fz_rh) * d * sin(lambda) * sin(delta) +
           (fz_lh - fz_rh) * d * sin(nu) * cos(delta); /* 001 eq. 13 */
}

double sl_rm_vertical_moment_side(int side, double fz, double d, double trail, double lambda,
                                  double nu, double delta)
{
    /* eq. 13 per side, plus the caster-trail terms of the exact projection (header). */
    return -fz * (d * sin(lambda) - trail * sin(nu)) * sin(delta) +
           (double)side * fz * (d * sin(nu) + trail * sin(lambda)) * cos(delta);
}

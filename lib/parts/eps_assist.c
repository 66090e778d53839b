/* eps_assist.c — EPS assistance laws (see eps_assist.h; paper §3.1.3 and Fig. 2). */
#include <math.h>

#include "eps_assist.h"

int sl_assist_check(const sl_assist *a, sl_error *err)
{
    if (!(a->i_max > 0) || !isfinite(a->i_max))
        return sl_error_set(err, SL_EPARAM, "i_max", "assist current limit i_max = %g A must be > 0",
                            a->i_max);
    switch (a->law) {
    case SL_ASSIST_CUBIC:
        if (!(a->k >= 0) || !isfinite(a->k))
            return sl_error_set(err, SL_EPARAM, "k", "assist gain k = %g must be >= 0", a->k);
        if (!(a->eps_kph > 0) || !isfinite(a->eps_kph))
            return sl_error_set(err, SL_EPARAM, "eps_kph",
                                "assist offset eps = %g km/h must be > 0 (it avoids V + eps = 0)",
                                a->eps_kph);
        return 0;
    case SL_ASSIST_BROKEN_LINE:
        if (!(a->t1 > a->t0) || !isfinite(a->t1))
            return sl_error_set(err, SL_EPARAM, "t1",
                                "broken-line knee t1 = %g N·m must be above the dead zone t0 = %g",
                                a->t1, a->t0);
        if (!(a->g2 >= 0) || !isfinite(a->g2))
            return sl_error_set(err, SL_EPARAM, "g2", "second slope g2 = %g must be >= 0", a->g2);
        /* fall through */
    case SL_ASSIST_LINEAR:
        if (!(a->t0 >= 0) || !isfinite(a->t0))
            return sl_error_set(err, SL_EPARAM, "t0", "dead zone t0 = %g N·m must be >= 0", a->t0);
        if (!(a->g1 >= 0) || !isfinite(a->g1))
            return sl_error_set(err, SL_EPARAM, "g1", "slope g1 = %g must be >= 0", a->g1);
        if (!(a->v_ref_kph > 0) || !isfinite(a->v_ref_kph))
            return sl_error_set(err, SL_EPARAM, "v_ref_kph", "v_ref = %g km/h must be > 0",
                                a->v_ref_kph);
        return 0;
    case SL_ASSIST_NONE:
        return 0;
    }
    return sl_error_set(err, SL_EPARAM, "law", "assist law %d is unknown", (int)a->law);
}

double sl_assist_current(const sl_assist *a, double t, double v_kph)
{
    double v = fabs(v_kph), i = 0.0, m = fabs(t), s = t < 0 ? -1.0 : 1.0;
    switch (a->law) {
    case SL_ASSIST_CUBIC:
        i = a->k * t * t * t / (v + a->eps_kph); /* §3.1.3: I = k T³ / (V + ε) */
        break;
    case SL_ASSIST_LINEAR:
        if (m > a->t0)
            i = s * a->g1 / (1.0 + v / a->v_ref_kph) * (m - a->t0); /* Fig. 2, linear */
        break;
    case SL_ASSIST_BROKEN_LINE: {
        double f = 1.0 / (1.0 + v / a->v_ref_kph);
        if (m > a->t1)
            i = s * f * (a->g1 * (a->t1 - a->t0) + a->g2 * (m - a->t1)); /* Fig. 2, broken line */
        else if (m > a->t0)
            i = s * f * a->g1 * (m - a->t0);
        break;
    }
    case SL_ASSIST_NONE:
        break;
    }
    if (i > a->i_max)
        i = a->i_max;
    else if (i < -a->i_max)
        i = -a->i_max;
    return i;
}

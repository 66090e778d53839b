/* friction.c — the friction laws of friction.h: regularised Coulomb, tanh, Dahl, LuGre.
 *
 * References: P. R. Dahl, "A solid friction model", Aerospace Corp. TOR-0158(3107-18)-1, 1968;
 * C. Canudas de Wit, H. Olsson, K. J. Åström, P. Lischinsky, "A new model for control of systems
 * with friction", IEEE TAC 40(3), 1995, eqs. (2)–(5); H. Olsson et al., "Friction models and
 * friction compensation", Eur. J. Control 4, 1998 (velocity-dependent σ1 for passivity). */
#include <math.h>

#include "friction.h"

static const char *law_name(sl_friction_law law)
{
    switch (law) {
    case SL_FRICTION_COULOMB:
        return "coulomb";
    case SL_FRICTION_TANH:
        return "tanh";
    case SL_FRICTION_DAHL:
        return "dahl";
    case SL_FRICTION_LUGRE:
        return "lugre";
    }
    return "unknown";
}

/* Fails with a message "<name>: <field> = <value> <why> (law <law>)". */
static int bad(sl_error *err, const char *name, const char *field, double v, const char *why,
               sl_friction_law law)
{
    return sl_error_set(err, SL_EPARAM, field, "%s%s%s = %g %s (friction law %s)",
                        name ? name : "", name ? ": " : "", field, v, why, law_name(law));
}

int sl_friction_check(const sl_friction *f, const char *name, sl_error *err)
{
    if (!(f->fv >= 0) || !isfinite(f->fv))
        return bad(err, name, "fv", f->fv, "must be a finite value >= 0", f->law);
    switch (f->law) {
    case SL_FRICTION_COULOMB:
        if (!(f->fc >= 0) || !isfinite(f->fc))
            return bad(err, name, "fc", f->fc, "must be a finite value >= 0", f->law);
        if (!(f->v_reg > 0) || !isfinite(f->v_reg))
            return bad(err, name, "v_reg", f->v_reg, "must be > 0", f->law);
        return 0;
    case SL_FRICTION_TANH:
        if (!(f->c1 >= 0) || !isfinite(f->c1))
            return bad(err, name, "c1", f->c1, "must be a finite value >= 0", f->law);
        if (!(f->c2 > 0) || !isfinite(f->c2))
            return bad(err, name, "c2", f->c2, "must be > 0", f->law);
        return 0;
    case SL_FRICTION_LUGRE:
        if (!(f->fs >= f->fc) || !isfinite(f->fs))
            return bad(err, name, "fs", f->fs, "must be finite and >= fc", f->law);
        if (!(f->vs > 0) || !isfinite(f->vs))
            return bad(err, name, "vs", f->vs, "must be > 0", f->law);
        if (!(f->sigma1 >= 0) || !isfinite(f->sigma1))
            return bad(err, name, "sigma1", f->sigma1, "must be a finite value >= 0", f->law);
        /* fc and sigma0 are checked as for Dahl */
        /* fall through */
    case SL_FRICTION_DAHL:
        if (!(f->fc >= 0) || !isfinite(f->fc))
            return bad(err, name, "fc", f->fc, "must be a finite value >= 0", f->law);
        if (!(f->sigma0 > 0) || !isfinite(f->sigma0))
            return bad(err, name, "sigma0", f->sigma0, "must be > 0", f->law);
        return 0;
    }
    return sl_error_set(err, SL_EPARAM, "law", "%s%sfriction law %d is unknown", name ? name : "",
                        name ? ": " : "", (int)f->law);
}

int sl_friction_has_state(const sl_friction *f)
{
    return f->law == SL_FRICTION_DAHL || f->law == SL_FRICTION_LUGRE;
}

/* LuGre's g(v): the Stribeck curve between the static and the kinetic level. */
static double lugre_g(const sl_friction *f, double v)
{
    double r = v / f->vs;
    return f->fc + (f->fs - f->fc) * exp(-r * r);
}

double sl_friction_state_rate(const sl_friction *f, double v, double z)
{
    switch (f->law) {
    case SL_FRICTION_DAHL:
        if (f->fc <= 0)
            return 0.0;
        return v - f->sigma0 * fabs(v) * z / f->fc; /* Dahl: dz/dt = v (1 − σ0 z sgn(v) / Fc) */
    case SL_FRICTION_LUGRE: {
        double g = lugre_g(f, v);
        if (g <= 0)
            return 0.0;
        return v - f->sigma0 * fabs(v) * z / g; /* CdW 1995 eq. (2) */
    }
    default:
        return 0.0;
    }
}

double sl_friction_dry_force(const sl_friction *f, double v, double z)
{
    switch (f->law) {
    case SL_FRICTION_COULOMB: {
        double s = v / f->v_reg;
        if (s > 1)
            s = 1;
        else if (s < -1)
            s = -1;
        return f->fc * s;
    }
    case SL_FRICTION_TANH:
        return f->c1 * tanh(f->c2 * v);
    case SL_FRICTION_DAHL:
        return f->fc > 0 ? f->sigma0 * z : 0.0;
    case SL_FRICTION_LUGRE: {
        if (lugre_g(f, v) <= 0)
            return 0.0;
        double r = v / f->vs;
        double s1 = f->sigma1 * exp(-r * r);
        return f->sigma0 * z + s1 * sl_friction_state_rate(f, v, z); /* CdW 1995 eq. (3) */
    }
    }
    return 0.0;
}

double sl_friction_eval(const sl_friction *f, double v, double z, double *zdot)
{
    if (f->law != SL_FRICTION_LUGRE) {
        *zdot = sl_friction_state_rate(f, v, z);
        return sl_friction_dry_force(f, v, z) + f->fv * v;
    }
    double r = v / f->vs, e = exp(-r * r);
    double g = f->fc + (f->fs - f->fc) * e; /* lugre_g */
    if (g <= 0) {
        *zdot = 0.0;
        return 0.0 + f->fv * v;
    }
    double dz = v - f->sigma0 * fabs(v) * z / g; /* CdW 1995 eq. (2) */
    double s1 = f->sigma1 * e;
    *zdot = dz;
    return f->sigma0 * z + s1 * dz + f->fv * v; /* eq. (3) */
}

double sl_friction_force(const sl_friction *f, double v, double z)
{
    return sl_friction_dry_force(f, v, z) + f->fv * v;
}

double sl_friction_breakaway(const sl_friction *f)
{
    switch (f->law) {
    case SL_FRICTION_TANH:
        return f->c1;
    case SL_FRICTION_LUGRE:
        return f->fs;
    default:
        return f->fc;
    }
}

double sl_friction_steady_state(const sl_friction *f, double v)
{
    double sgn = v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0);
    switch (f->law) {
    case SL_FRICTION_DAHL:
        return f->fc / f->sigma0 * sgn;
    case SL_FRICTION_LUGRE:
        return lugre_g(f, v) / f->sigma0 * sgn;
    default:
        return 0.0;
    }
}

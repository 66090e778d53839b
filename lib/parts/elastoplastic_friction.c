/* elastoplastic_friction.c — the single-state elasto-plastic friction law (see the header). */
#include <math.h>

#include "elastoplastic_friction.h"

#define PI 3.14159265358979323846

double sl_ep_friction_alpha(const sl_ep_friction *p, double z, double v)
{
    if (p->dahl) /* Dahl: ż = v − |v| z / z_ss everywhere (hysteresis, no elastic range) */
        return 1.0;
    /* Unloading (sliding against the deflection) is always elastic. */
    if (v * z <= 0)
        return 0.0;
    double zss = p->slip_force / p->stiffness;
    double zba = p->breakaway_ratio * zss;
    double az = fabs(z);
    if (az <= zba)
        return 0.0;
    if (az >= zss)
        return 1.0;
    return 0.5 + 0.5 * sin(PI * (az - 0.5 * (zss + zba)) / (zss - zba));
}

double sl_ep_friction_rate(const sl_ep_friction *p, double z, double v)
{
    double zss = p->slip_force / p->stiffness;
    /* z_ss carries the sign of v (Dupont et al.'s f_ss(v)): ż = v − α |v| z / z_ss. */
    return v - sl_ep_friction_alpha(p, z, v) * fabs(v) * z / zss;
}

double sl_ep_friction_force(const sl_ep_friction *p, double z, double zdot)
{
    return p->stiffness * z + p->damping * zdot;
}

double sl_ep_friction_breakaway(const sl_ep_friction *p)
{
    return p->breakaway_ratio * p->slip_force;
}

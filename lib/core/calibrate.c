/* calibrate.c — least-squares calibration of named free parameters against target metrics
 * (see steerlab/calibrate.h). MINPACK's lmdif (cminpack) does the fitting; LAPACKE's SVD judges
 * whether the problem is well posed. */
#include <cminpack.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "steerlab/calibrate.h"
#include "steerlab/params.h"
#include "steerlab/run.h"

#define ILL_POSED_RATIO 1e-8

/* One target resolved to indices. */
typedef struct target_ix {
    int metric;
    int set_ix[SL_CALIB_MAX_SET];
} target_ix;

/* Everything the residual function needs; lives on sl_calibrate's stack. */
typedef struct fit_ctx {
    const sl_model *m;
    const double *base;
    const int *free_ix;
    size_t nfree;
    const sl_calib_target *targets;
    const target_ix *tix;
    size_t ntargets;
    sl_run_options opt;
    double work[SL_MAX_PARAMS];
    double metrics[SL_MAX_METRICS];
    double last_metric[SL_CALIB_MAX_TARGETS];
    int nfev;
    int failed;      /* a run failed: err holds why */
    sl_error err;
} fit_ctx;

static double target_scale(const sl_calib_target *t)
{
    if (t->scale > 0)
        return t->scale;
    return fmax(fabs(t->value), 1e-12);
}

/* The parameters' own scale for the Jacobian check: the value, or a thousandth of the range. */
static double param_scale(const sl_param *p, double x)
{
    return fmax(fabs(x), 1e-3 * (p->max - p->min));
}

/* Scaled residuals at free values x (clamped into the table's ranges). Returns 0, or −1 after
 * recording a failed run in c->err. */
static int residuals(fit_ctx *c, const double *x, double *fvec)
{
    memcpy(c->work, c->base, c->m->nparams * sizeof(double));
    for (size_t j = 0; j < c->nfree; j++) {
        const sl_param *p = &c->m->params[c->free_ix[j]];
        c->work[c->free_ix[j]] = fmin(p->max, fmax(p->min, x[j]));
    }
    for (size_t i = 0; i < c->ntargets; i++) {
        double saved[SL_CALIB_MAX_SET];
        const sl_calib_target *t = &c->targets[i];
        for (size_t k = 0; k < t->nset; k++) {
            saved[k] = c->work[c->tix[i].set_ix[k]];
            c->work[c->tix[i].set_ix[k]] = t->set[k].value;
        }
        int rc = sl_run(c->m, c->work, &c->opt, NULL, c->metrics, &c->err);
        c->nfev++;
        for (size_t k = t->nset; k-- > 0;)
            c->work[c->tix[i].set_ix[k]] = saved[k];
        if (rc != 0) {
            c->failed = 1;
            return -1;
        }
        double v = c->metrics[c->tix[i].metric];
        c->last_metric[i] = v;
        if (!isfinite(v)) {
            sl_error_set(&c->err, SL_ESOLVER, t->metric,
                         "target %zu: metric %s is not finite (%g) at the trial values", i,
                         t->metric, v);
            c->failed = 1;
            return -1;
        }
        fvec[i] = (v - t->value) / target_scale(t);
    }
    return 0;
}

static int lm_fcn(void *p, int m, int n, const double *x, double *fvec, int iflag)
{
    (void)m;
    (void)n;
    (void)iflag;
    return residuals(p, x, fvec);
}

/* Forward-difference Jacobian of the scaled residuals, columns scaled by the parameter scale,
 * row-major ntargets × nfree; then its singular values. Writes cond (max/min) and the index of
 * the free parameter weighing most in the weakest direction. Returns 0 or −1 (run failed). */
static int conditioning(fit_ctx *c, const double *x, double *cond, size_t *weakest)
{
    double f0[SL_CALIB_MAX_TARGETS], f1[SL_CALIB_MAX_TARGETS];
    double jac[SL_CALIB_MAX_TARGETS * SL_CALIB_MAX_FREE];
    double xs[SL_CALIB_MAX_FREE];
    size_t m = c->ntargets, n = c->nfree;
    if (residuals(c, x, f0) != 0)
        return -1;
    memcpy(xs, x, n * sizeof(double));
    for (size_t j = 0; j < n; j++) {
        const sl_param *p = &c->m->params[c->free_ix[j]];
        double s = param_scale(p, x[j]);
        double h = 1e-6 * s;
        if (x[j] + h > p->max)
            h = -h;
        xs[j] = x[j] + h;
        if (residuals(c, xs, f1) != 0)
            return -1;
        xs[j] = x[j];
        for (size_t i = 0; i < m; i++)
            jac[i * n + j] = (f1[i] - f0[i]) / h * s;
    }
    double sv[SL_CALIB_MAX_FREE], vt[SL_CALIB_MAX_FREE * SL_CALIB_MAX_FREE];
    double superb[SL_CALIB_MAX_FREE];
    double u_dummy[1];
    lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', (lapack_int)m, (lapack_int)n,
                                     jac, (lapack_int)n, sv, u_dummy, 1, vt, (lapack_int)n,
                                     superb);
    if (info != 0) {
        sl_error_set(&c->err, SL_ESOLVER, "", "SVD of the calibration Jacobian failed (%d)",
                     (int)info);
        c->failed = 1;
        return -1;
    }
    *cond = sv[n - 1] > 0 ? sv[0] / sv[n - 1] : INFINITY;
    size_t w = 0;
    for (size_t j = 1; j < n; j++)
        if (fabs(vt[(n - 1) * n + j]) > fabs(vt[(n - 1) * n + w]))
            w = j;
    *weakest = w;
    return 0;
}

/* Resolves and checks names; fills free_ix and tix. */
static int resolve(const sl_model *m, const char *const *free_names, size_t nfree,
                   const sl_calib_target *targets, size_t ntargets, int *free_ix,
                   target_ix *tix, sl_error *err)
{
    if (nfree == 0)
        return sl_error_set(err, SL_EPARAM, "free", "calibration of %s needs at least one free "
                            "parameter", m->name);
    if (nfree > SL_CALIB_MAX_FREE)
        return sl_error_set(err, SL_EPARAM, "free", "%zu free parameters; at most %d", nfree,
                            SL_CALIB_MAX_FREE);
    if (ntargets > SL_CALIB_MAX_TARGETS)
        return sl_error_set(err, SL_EPARAM, "targets", "%zu targets; at most %d", ntargets,
                            SL_CALIB_MAX_TARGETS);
    if (nfree > ntargets)
        return sl_error_set(err, SL_EPARAM, "free",
                            "ill-posed calibration: %zu free parameters but only %zu targets; "
                            "the fit is underdetermined",
                            nfree, ntargets);
    for (size_t j = 0; j < nfree; j++) {
        int k = free_names[j] ? sl_param_index(m, free_names[j]) : -1;
        if (k < 0)
            return sl_error_set(err, SL_ENOTFOUND, free_names[j] ? free_names[j] : "",
                                "free parameter '%s' is not a parameter of %s",
                                free_names[j] ? free_names[j] : "(null)", m->name);
        if (m->params[k].kind != SL_REAL)
            return sl_error_set(err, SL_EPARAM, free_names[j],
                                "free parameter %s is not real-valued; only real parameters "
                                "can be fitted",
                                free_names[j]);
        for (size_t i = 0; i < j; i++)
            if (free_ix[i] == k)
                return sl_error_set(err, SL_EPARAM, free_names[j],
                                    "free parameter %s is named twice", free_names[j]);
        free_ix[j] = k;
    }
    for (size_t i = 0; i < ntargets; i++) {
        const sl_calib_target *t = &targets[i];
        int k = t->metric ? sl_metric_index(m, t->metric) : -1;
        if (k < 0)
            return sl_error_set(err, SL_ENOTFOUND, t->metric ? t->metric : "",
                                "target %zu: '%s' is not a metric of %s", i,
                                t->metric ? t->metric : "(null)", m->name);
        if (!isfinite(t->value) || !(t->scale >= 0))
            return sl_error_set(err, SL_EPARAM, t->metric,
                                "target %zu: value %g / scale %g must be finite, scale >= 0", i,
                                t->value, t->scale);
        tix[i].metric = k;
        if (t->nset > SL_CALIB_MAX_SET)
            return sl_error_set(err, SL_EPARAM, t->metric, "target %zu: %zu settings; at most %d",
                                i, t->nset, SL_CALIB_MAX_SET);
        for (size_t s = 0; s < t->nset; s++) {
            int q = t->set[s].param ? sl_param_index(m, t->set[s].param) : -1;
            if (q < 0)
                return sl_error_set(err, SL_ENOTFOUND, t->set[s].param ? t->set[s].param : "",
                                    "target %zu sets '%s', which is not a parameter of %s", i,
                                    t->set[s].param ? t->set[s].param : "(null)", m->name);
            for (size_t j = 0; j < nfree; j++)
                if (free_ix[j] == q)
                    return sl_error_set(err, SL_EPARAM, t->set[s].param,
                                        "target %zu sets %s, which is also a free parameter", i,
                                        t->set[s].param);
            int rc = sl_param_check(&m->params[q], t->set[s].value, err);
            if (rc != 0)
                return rc;
            tix[i].set_ix[s] = q;
        }
    }
    return 0;
}

int sl_calibrate(const sl_model *m, const double *base, const char *const *free_names,
                 size_t nfree, const sl_calib_target *targets, size_t ntargets,
                 const sl_calib_options *copt, double *fitted, sl_calib_result *res,
                 sl_error *err)
{
    sl_error_clear(err);
    memset(res, 0, sizeof *res);
    int free_ix[SL_CALIB_MAX_FREE];
    target_ix tix[SL_CALIB_MAX_TARGETS];
    int rc = resolve(m, free_names, nfree, targets, ntargets, free_ix, tix, err);
    if (rc != 0)
        return rc;
    rc = sl_params_validate(m, base, err);
    if (rc != 0)
        return rc;

    fit_ctx c = {.m = m, .base = base, .free_ix = free_ix, .nfree = nfree, .targets = targets,
                 .tix = tix, .ntargets = ntargets};
    if (copt && copt->run)
        c.opt = *copt->run;
    else
        sl_run_options_init(&c.opt, m);
    double tol = (copt && copt->tol > 0) ? copt->tol : 1e-12;
    int maxfev = (copt && copt->max_evals > 0) ? copt->max_evals : 200 * ((int)nfree + 1);

    double x[SL_CALIB_MAX_FREE];
    for (size_t j = 0; j < nfree; j++)
        res->x0[j] = x[j] = base[free_ix[j]];

    double cond;
    size_t weak;
    if (conditioning(&c, x, &cond, &weak) != 0)
        goto err_run;
    if (!(cond * ILL_POSED_RATIO < 1))
        return sl_error_set(err, SL_EPARAM, free_names[weak],
                            "ill-posed calibration: the targets do not determine the free "
                            "parameters independently at the start (Jacobian condition %g); "
                            "%s is the least identifiable",
                            cond, free_names[weak]);

    int m_ = (int)ntargets, n_ = (int)nfree;
    double fvec[SL_CALIB_MAX_TARGETS], fjac[SL_CALIB_MAX_TARGETS * SL_CALIB_MAX_FREE];
    double diag[SL_CALIB_MAX_FREE], qtf[SL_CALIB_MAX_FREE], wa1[SL_CALIB_MAX_FREE],
        wa2[SL_CALIB_MAX_FREE], wa3[SL_CALIB_MAX_FREE], wa4[SL_CALIB_MAX_TARGETS];
    int ipvt[SL_CALIB_MAX_FREE], nfev = 0;
    for (size_t j = 0; j < nfree; j++)
        diag[j] = 1.0 / param_scale(&m->params[free_ix[j]], x[j]);
    int info = lmdif(lm_fcn, &c, m_, n_, x, fvec, tol, tol, 0.0, maxfev, 0.0, diag, 2, 100.0, 0,
                     &nfev, fjac, m_, ipvt, qtf, wa1, wa2, wa3, wa4);
    res->info = info;
    if (c.failed)
        goto err_run;
    if (info == 0)
        return sl_error_set(err, SL_EPARAM, "", "calibration: improper input to lmdif");
    if (info == 5)
        return sl_error_set(err, SL_ESOLVER, "",
                            "calibration did not converge within %d model runs", maxfev);

    for (size_t j = 0; j < nfree; j++) {
        const sl_param *p = &m->params[free_ix[j]];
        if (x[j] < p->min || x[j] > p->max)
            return sl_error_set(err, SL_EPARAM, p->name,
                                "calibration drove %s to %g, outside its range %g to %g; the "
                                "targets cannot be met within the table",
                                p->name, x[j], p->min, p->max);
    }
    if (conditioning(&c, x, &cond, &weak) != 0)
        goto err_run;
    if (!(cond * ILL_POSED_RATIO < 1))
        return sl_error_set(err, SL_EPARAM, free_names[weak],
                            "ill-posed calibration: at the solution the free parameters are not "
                            "independently determined (Jacobian condition %g); %s is the least "
                            "identifiable",
                            cond, free_names[weak]);
    res->cond = cond;
    if (residuals(&c, x, fvec) != 0)
        goto err_run;
    double ss = 0;
    for (size_t i = 0; i < ntargets; i++) {
        res->metric[i] = c.last_metric[i];
        res->residual[i] = c.last_metric[i] - targets[i].value;
        ss += fvec[i] * fvec[i];
    }
    res->rms_scaled = sqrt(ss / (double)ntargets);
    res->nfev = c.nfev;
    memcpy(fitted, base, m->nparams * sizeof(double));
    for (size_t j = 0; j < nfree; j++)
        fitted[free_ix[j]] = res->x[j] = x[j];
    return 0;

err_run:
    if (err)
        *err = c.err;
    return c.err.code ? c.err.code : SL_ESOLVER;
}

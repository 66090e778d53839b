/* steerlab/calibrate.h — fitting named free parameters of any registered model to target
 * metrics by least squares (MINPACK's Levenberg–Marquardt, lmdif, through cminpack).
 *
 * A target is one run condition (a few parameter settings on top of the base vector) and one
 * metric with its wanted value. Residual i = (metric_i − value_i) / scale_i. The free
 * parameters must be real-valued rows of the model's table; the fit refuses
 *   - no free parameter, more free parameters than targets, unknown or repeated names, or
 *     non-real rows (SL_EPARAM / SL_ENOTFOUND),
 *   - an ill-posed problem: a scaled Jacobian (∂r_i/∂x_j · s_j, s_j = max(|x_j|, 1e-3·range))
 *     whose smallest singular value is below 1e-8 of the largest, at the start or at the end —
 *     the message names the free parameter that weighs most in the unidentifiable combination
 *     (SL_EPARAM),
 *   - a step that leaves a parameter's [min, max] or a run that fails (the model's error, with the
 *     parameter values in the message), and no convergence within max_evals (SL_ESOLVER).
 * Runs go through sl_run, metrics only. Reentrant; no allocation beyond the stack. */
#ifndef STEERLAB_CALIBRATE_H
#define STEERLAB_CALIBRATE_H

#include "steerlab/model.h"

#define SL_CALIB_MAX_FREE 8
#define SL_CALIB_MAX_TARGETS 16
#define SL_CALIB_MAX_SET 6

/* One parameter setting of a target's run condition. */
typedef struct sl_calib_setting {
    const char *param;
    double value;
} sl_calib_setting;

/* One target: run the model with `set` applied to the base, read `metric`, want `value`.
 * scale (> 0) normalises the residual; 0 means max(|value|, 1e-12). */
typedef struct sl_calib_target {
    const char *metric;
    double value;
    double scale;
    sl_calib_setting set[SL_CALIB_MAX_SET];
    size_t nset;
} sl_calib_target;

/* Result of a fit (values in the table's units):
 *   x, x0            fitted and initial free values
 *   metric, residual model value and (metric − value) per target (unscaled)
 *   rms_scaled       sqrt(mean of the scaled residuals squared)
 *   cond             largest/smallest singular value of the scaled Jacobian at the end
 *   info             MINPACK's termination code (1–4 converged)
 *   nfev             model runs */
typedef struct sl_calib_result {
    double x[SL_CALIB_MAX_FREE];
    double x0[SL_CALIB_MAX_FREE];
    double metric[SL_CALIB_MAX_TARGETS];
    double residual[SL_CALIB_MAX_TARGETS];
    double rms_scaled;
    double cond;
    int info;
    int nfev;
} sl_calib_result;

/* Options (zero-initialise for defaults):
 *   tol        relative tolerance on the sum of squares and the step (0: 1e-12)
 *   max_evals  model runs allowed (0: 200·(nfree+1))
 *   run        run options for every evaluation (NULL: the model's defaults) */
typedef struct sl_calib_options {
    double tol;
    int max_evals;
    const sl_run_options *run;
} sl_calib_options;

/* Fits the free parameters named in free_names (nfree of them), starting from base (a valid
 * parameter vector of m, not modified), to the targets. On success writes the fitted full
 * parameter vector to fitted (m->nparams doubles) and the details to res; returns 0 or a
 * negative SL_E… code with err naming the parameter or target at fault. */
int sl_calibrate(const sl_model *m, const double *base, const char *const *free_names,
                 size_t nfree, const sl_calib_target *targets, size_t ntargets,
                 const sl_calib_options *copt, double *fitted, sl_calib_result *res,
                 sl_error *err);

#endif

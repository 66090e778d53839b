/* ode.c — the integrator wrapper over SUNDIALS CVODE 6.4 (see steerlab/ode.h).
 *
 * One sl_ode owns a SUNContext, an N_Vector, a dense matrix and a dense linear solver (Newton
 * iteration for both BDF and Adams). sl_ode_reset uses CVodeReInit, so a worker that runs
 * many cases of a sweep creates the solver once. Cancellation and the wall-time limit are
 * checked inside the right-hand side wrapper: a raised flag makes the RHS fail fatally, CVODE
 * returns at once, and the failure is reported as SL_ECANCELED / SL_ELIMIT. */
#include <math.h>
#include <stdlib.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "frame_out.h"
#include "steerlab/ode.h"

struct sl_ode {
    SUNContext ctx;
    void *cvode;
    N_Vector y;
    SUNMatrix a;
    SUNLinearSolver ls;
    size_t n;
    sl_rhs_fn rhs;
    void *user_data;
    double rtol, atol;      /* defaults from create */
    double t;               /* current time */
    long max_steps;         /* for the whole run, from the options */
    long steps_at_reset;
    sl_frame_out *out;      /* for cancel/deadline; may be NULL */
    int stop_code;          /* set by the RHS wrapper when it stopped the solver */
    unsigned calls;
};

/* The RHS CVODE calls: checks the stop conditions, then calls the model's RHS on raw arrays. */
static int rhs_wrapper(sunrealtype t, N_Vector y, N_Vector ydot, void *data)
{
    sl_ode *ode = data;
    if (ode->out) {
        if (ode->out->opt->cancel && atomic_load(ode->out->opt->cancel)) {
            ode->stop_code = SL_ECANCELED;
            return -1;
        }
        if ((++ode->calls & 255u) == 0 && sl__deadline_passed(ode->out)) {
            ode->stop_code = SL_ELIMIT;
            return -1;
        }
    }
    return ode->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), ode->user_data);
}

static void silent_errors(int code, const char *module, const char *function, char *msg,
                          void *data)
{
    (void)code;
    (void)module;
    (void)function;
    (void)msg;
    (void)data;
}

void sl_ode_destroy(sl_ode *ode)
{
    if (ode == NULL)
        return;
    CVodeFree(&ode->cvode);
    if (ode->ls)
        SUNLinSolFree(ode->ls);
    if (ode->a)
        SUNMatDestroy(ode->a);
    if (ode->y)
        N_VDestroy(ode->y);
    if (ode->ctx)
        SUNContext_Free(&ode->ctx);
    free(ode);
}

int sl_ode_create(sl_ode **out, size_t n, sl_rhs_fn rhs, void *user_data, sl_ode_method method,
                  double rtol, double atol, sl_error *err)
{
    *out = NULL;
    sl_ode *ode = calloc(1, sizeof *ode);
    if (ode == NULL)
        return sl_error_set(err, SL_ENOMEM, "", "out of memory creating the integrator");
    ode->n = n;
    ode->rhs = rhs;
    ode->user_data = user_data;
    ode->rtol = rtol;
    ode->atol = atol;
    if (SUNContext_Create(NULL, &ode->ctx) != 0)
        goto err_sundials;
    ode->y = N_VNew_Serial((sunindextype)n, ode->ctx);
    if (ode->y == NULL)
        goto err_sundials;
    N_VConst(0.0, ode->y);
    ode->cvode = CVodeCreate(method == SL_ODE_BDF ? CV_BDF : CV_ADAMS, ode->ctx);
    if (ode->cvode == NULL || CVodeInit(ode->cvode, rhs_wrapper, 0.0, ode->y) != CV_SUCCESS)
        goto err_sundials;
    if (CVodeSetUserData(ode->cvode, ode) != CV_SUCCESS ||
        CVodeSStolerances(ode->cvode, rtol, atol) != CV_SUCCESS)
        goto err_sundials;
    /* Newton with a dense direct solver for both methods: CVODE 6.4's fixed-point solver
     * treats a fatal RHS failure as recoverable and shrinks the step until mxstep, so a
     * failing model would hang instead of failing. The systems here are small (< 50 states),
     * so the finite-difference Jacobian costs little. */
    ode->a = SUNDenseMatrix((sunindextype)n, (sunindextype)n, ode->ctx);
    ode->ls = ode->a ? SUNLinSol_Dense(ode->y, ode->a, ode->ctx) : NULL;
    if (ode->ls == NULL || CVodeSetLinearSolver(ode->cvode, ode->ls, ode->a) != CV_SUCCESS)
        goto err_sundials;
    /* lib never prints: CVODE's messages are dropped, its return flag is reported instead. */
    if (CVodeSetErrHandlerFn(ode->cvode, silent_errors, NULL) != CV_SUCCESS)
        goto err_sundials;
    *out = ode;
    return 0;

err_sundials:
    sl_ode_destroy(ode);
    return sl_error_set(err, SL_ENOMEM, "", "could not create the CVODE integrator (n = %zu)", n);
}

int sl_ode_reset(sl_ode *ode, double t0, const double *y0, const sl_run_options *opt,
                 sl_frame_out *out, sl_error *err)
{
    double *y = N_VGetArrayPointer(ode->y);
    for (size_t i = 0; i < ode->n; i++)
        y[i] = y0[i];
    ode->t = t0;
    ode->out = out;
    ode->stop_code = 0;
    ode->calls = 0;
    ode->max_steps = opt && opt->max_steps > 0 ? opt->max_steps : 10000000L;
    double rtol = opt && opt->rtol > 0 ? opt->rtol : ode->rtol;
    double atol = opt && opt->atol > 0 ? opt->atol : ode->atol;
    if (CVodeReInit(ode->cvode, t0, ode->y) != CV_SUCCESS ||
        CVodeSStolerances(ode->cvode, rtol, atol) != CV_SUCCESS)
        return sl_error_set(err, SL_ESOLVER, "", "CVODE re-initialisation failed at t = %g", t0);
    ode->steps_at_reset = 0;
    return 0;
}

int sl_ode_set_max_step(sl_ode *ode, double hmax, sl_error *err)
{
    if (CVodeSetMaxStep(ode->cvode, hmax > 0 ? hmax : 0.0) != CV_SUCCESS)
        return sl_error_set(err, SL_EPARAM, "", "invalid maximum step %g s", hmax);
    return 0;
}

long sl_ode_steps(const sl_ode *ode)
{
    long nst = 0;
    CVodeGetNumSteps(ode->cvode, &nst);
    return nst;
}

int sl_ode_advance(sl_ode *ode, double tout, double *y, sl_error *err)
{
    if (tout > ode->t) {
        long left = ode->max_steps - sl_ode_steps(ode);
        if (left <= 0)
            return sl_error_set(err, SL_ELIMIT, "max_steps",
                                "integrator step limit max_steps = %ld reached at t = %g s",
                                ode->max_steps, ode->t);
        CVodeSetMaxNumSteps(ode->cvode, left);
        sunrealtype tret = ode->t;
        int flag = CVode(ode->cvode, tout, ode->y, &tret, CV_NORMAL);
        ode->t = tret;
        if (flag < 0) {
            if (ode->stop_code == SL_ECANCELED)
                return sl_error_set(err, SL_ECANCELED, "", "run canceled at t = %g s", tret);
            if (ode->stop_code == SL_ELIMIT)
                return sl_error_set(err, SL_ELIMIT, "max_wall_s",
                                    "wall-time limit reached at t = %g s", tret);
            if (flag == CV_TOO_MUCH_WORK)
                return sl_error_set(err, SL_ELIMIT, "max_steps",
                                    "integrator step limit max_steps = %ld reached at t = %g s",
                                    ode->max_steps, tret);
            char *name = CVodeGetReturnFlagName(flag); /* malloc'd by CVODE */
            sl_error_set(err, SL_ESOLVER, "", "CVODE failed at t = %g s (flag %d: %s)", tret,
                         flag, name ? name : "?");
            free(name);
            return SL_ESOLVER;
        }
        ode->t = tout;
    }
    const double *src = N_VGetArrayPointer(ode->y);
    for (size_t i = 0; i < ode->n; i++)
        y[i] = src[i];
    return 0;
}

int sl_ode_stream(sl_ode *ode, const sl_run_options *opt, sl_output_fn output, void *user_data,
                  double *y, double *values, sl_frame_out *out, sl_error *err)
{
    long frames = sl_frame_count(opt->duration_s, opt->sample_rate_hz);
    double t0 = ode->t;
    for (long k = 0; k < frames; k++) {
        double t = t0 + sl_frame_time(k, opt->sample_rate_hz);
        int rc = sl_ode_advance(ode, t, y, err);
        if (rc != 0)
            return rc;
        rc = output(t, y, values, user_data);
        if (rc != 0)
            return rc;
        rc = sl_emit(out, t, values);
        if (rc != 0)
            return rc;
    }
    return 0;
}

/* steerlab/ode.h — the integrator wrapper over SUNDIALS CVODE.
 *
 * Models give a right-hand side of the SUNDIALS/GSL shape
 *     int rhs(double t, const double y[], double dydt[], void *user_data)
 * (0 ok, > 0 recoverable — CVODE retries with a smaller step —, < 0 fatal) and an output
 * function that maps the state to the model's channel vector. sl_ode_stream() integrates from
 * t0 and emits one frame at each t_n = n / rate (never accumulated), honouring the run's step
 * limit, wall-time limit and cancel flag, and reports a solver failure as SL_ESOLVER — never as
 * a silently truncated series. */
#ifndef STEERLAB_ODE_H
#define STEERLAB_ODE_H

#include "steerlab/model.h"

typedef int (*sl_rhs_fn)(double t, const double y[], double dydt[], void *user_data);

/* Maps state y at time t to the channel vector `values` (m->nchannels entries). Returns 0 or
 * a negative code (which stops the run). May update the model's running statistics. */
typedef int (*sl_output_fn)(double t, const double y[], double *values, void *user_data);

typedef enum sl_ode_method {
    SL_ODE_BDF = 0,  /* stiff problems: BDF with Newton and a dense direct solver */
    SL_ODE_ADAMS = 1 /* smooth, non-stiff problems: Adams–Moulton with fixed-point iteration */
} sl_ode_method;

typedef struct sl_ode sl_ode;

/* Creates an integrator for n states. rtol/atol are the defaults used when the run options
 * leave them 0. *out is NULL on failure. */
int sl_ode_create(sl_ode **out, size_t n, sl_rhs_fn rhs, void *user_data, sl_ode_method method,
                  double rtol, double atol, sl_error *err);

/* Frees everything; NULL is a no-op. */
void sl_ode_destroy(sl_ode *ode);

/* Restarts at (t0, y0) with the run's tolerances and limits (CVodeReInit: no reallocation).
 * Must be called before sl_ode_advance / sl_ode_stream. */
int sl_ode_reset(sl_ode *ode, double t0, const double *y0, const sl_run_options *opt,
                 sl_frame_out *out, sl_error *err);

/* Integrates to tout and copies the state into y. Returns 0, SL_ECANCELED, SL_ELIMIT or
 * SL_ESOLVER (with CVODE's flag and t in the message). */
int sl_ode_advance(sl_ode *ode, double tout, double *y, sl_error *err);

/* Limits the step size (e.g. to resolve a forcing period); 0 removes the limit. */
int sl_ode_set_max_step(sl_ode *ode, double hmax, sl_error *err);

/* Total steps taken since the last reset. */
long sl_ode_steps(const sl_ode *ode);

/* The usual loop: from the reset state, emits frames n = 0 … N of opt (t = t0 + n/rate),
 * computing each frame's values with output() and handing them to out. y holds the final state
 * on return. values must have room for the model's nchannels. */
int sl_ode_stream(sl_ode *ode, const sl_run_options *opt, sl_output_fn output, void *user_data,
                  double *y, double *values, sl_frame_out *out, sl_error *err);

#endif

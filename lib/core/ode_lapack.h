/* ode_lapack.h — private: CVODE's dense linear solver on LAPACK (see ode_lapack.c). */
#ifndef SL_ODE_LAPACK_H
#define SL_ODE_LAPACK_H

#include <stddef.h>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

/* A dense direct solver for n×n SUNDenseMatrix systems; NULL when out of memory. Freed by
 * SUNLinSolFree. */
SUNLinearSolver sl__lapack_dense_solver(size_t n, SUNContext ctx);

#endif

/* steerlab/linalg.h — dense linear algebra through LAPACKE. */
#ifndef STEERLAB_LINALG_H
#define STEERLAB_LINALG_H

#include <stddef.h>

#include "steerlab/error.h"

#define SL_EIG_MAX 16

/* Eigenvalues of the n×n row-major matrix a (n <= SL_EIG_MAX; a is not modified), into
 * re[n], im[n]. Returns 0 or SL_ESOLVER when LAPACK does not converge. */
int sl_eigenvalues(size_t n, const double *a, double *re, double *im, sl_error *err);

/* Solves the n×n row-major system a·x = b in place (b becomes x). Returns 0 or SL_ESOLVER
 * when a is singular. a is not modified. */
int sl_solve(size_t n, const double *a, double *b, sl_error *err);

#endif

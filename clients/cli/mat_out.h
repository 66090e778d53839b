/* mat_out.h — MATLAB MAT files (v5, zlib-compressed; libmatio) of a run and of a sweep, for
 * `steerlab run … --mat FILE` and `steerlab sweep … --mat FILE`. Loaded with MATLAB's
 * load(FILE) or scipy.io.loadmat. Variable names are the tables' own names (unit-suffixed
 * identifiers, valid in MATLAB); every value is the double the JSON output prints. */
#ifndef SL_CLI_MAT_OUT_H
#define SL_CLI_MAT_OUT_H

#include "steerlab/error.h"
#include "steerlab/model.h"
#include "steerlab/result.h"

struct sl_sweep;

/* A run: `t` and one column (frames × 1) per output channel (opt's subset, or all), structs
 * `metrics` (name → value, NaN where none exists), `params` (every parameter; a choice as its
 * option name) and `units` (channel, metric and parameter name → unit), and `model` (its
 * name). series may be NULL (no frames written). Returns 0, or SL_EIO/SL_EPARAM with err set
 * (cannot write the file; a name that is not a MATLAB identifier or is used twice). */
int cli_mat_write_run(const char *path, const sl_model *m, const double *params,
                      const double *metrics, const sl_run_options *opt, const sl_series *series,
                      sl_error *err);

/* A sweep (after it has ended): columns over its cases (cases × 1) `case` (index in the
 * design), one per factor of the design and one per recorded metric (NaN unless the case is
 * ok), a cell `status` ("ok", "failed", "canceled", …), structs `base` (the base parameter
 * vector) and `units`, and `model`, `design`. Same return values as cli_mat_write_run. */
int cli_mat_write_sweep(const char *path, struct sl_sweep *sw, sl_error *err);

#endif

/* study_spec.h — private to lib/run: the design objects of the study kinds (montecarlo,
 * morris, sobol) read from a sweep spec; called by lib/run/sweep_spec.c's read_design. */
#ifndef SL_STUDY_SPEC_H
#define SL_STUDY_SPEC_H

#include "steerlab/study.h"

struct cJSON; /* cjson/cJSON.h, through lib/core/json_util.h in the .c files */

/* Reads `design` (its "type" already found to be the study kind `kind`) into cs. metrics are
 * the spec's recorded metrics (limits must name one of them). Errors name the key. */
int sl__study_read_design(const sl_model *m, const double *base, const size_t *metrics,
                          size_t nmetrics, const struct cJSON *design, sl_design_kind kind,
                          size_t max_cases, sl_caseset *cs, sl_error *err);

#endif

/* staged.h — private to lib/run: staged screening specs (design type "staged"), read by
 * lib/run/sweep_spec.c. */
#ifndef SL_STAGED_H
#define SL_STAGED_H

#include "steerlab/sweep.h"

struct cJSON; /* cjson/cJSON.h, through lib/core/json_util.h in the .c files */

/* Non-zero when the spec tree's design is {"type":"staged", …}. */
int sl__staged_is(const struct cJSON *root);

/* Runs the screening stage of a staged spec (root) in the calling thread, ranks its factors,
 * and builds *derived: the same spec with the design replaced by a sobol design over the kept
 * factors, carrying the "screening" record (every factor's share, kept or dropped and why).
 * The caller parses *derived as an ordinary spec and cJSON_Delete()s it. */
int sl__staged_derive(const struct cJSON *root, sl_model_lookup find, size_t max_cases,
                      struct cJSON **derived, sl_error *err);

#endif

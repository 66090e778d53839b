/* study.h — private to lib/doe: what the study designs share. */
#ifndef SL_DOE_STUDY_H
#define SL_DOE_STUDY_H

#include "steerlab/study.h"

/* Checks the factors of a study (real parameters only) and the case count against max_cases
 * before anything is allocated. */
int sl__study_check(const sl_model *m, size_t nfactors, const size_t *params, double ncases,
                    size_t max_cases, sl_design_kind kind, sl_error *err);

/* sl_dist_check of each factor's distribution, and its support inside the parameter's
 * [min, max] (a normal is truncated there by the spec reader; any other is refused). */
int sl__study_check_dists(const sl_model *m, size_t nfactors, const size_t *params,
                          const sl_dist *dist, sl_error *err);

/* Turns values[ncases × nfactors] (still the caller's) into cs, range-checked like every
 * design, and attaches a copy of st holding `unit` (may be NULL; taken also on failure). */
int sl__study_caseset(sl_caseset *cs, sl_design_kind kind, const sl_model *m,
                      const double *base, size_t nfactors, const size_t *params,
                      const double *values, size_t ncases, const sl_study *st, double *unit,
                      size_t max_cases, sl_error *err);

/* The failure modes of a montecarlo study (study_json.c): mode 0 is in spec, 1 + 2l (2 + 2l)
 * below (above) limit l, nmodes-1 a failed run. count[c] cases each; shift[c*k + j] how far
 * factor j's mean over those cases lies from its mean over every case that ran, in sd of
 * factor j; contributor[c] the factor of the largest |shift|; mode[i] each case's mode. */
typedef struct sl__study_modes {
    size_t nmodes, ran;
    size_t *count;
    double *shift;
    size_t *mode;
    size_t contributor[2 + 2 * SL_MAX_METRICS];
} sl__study_modes;

int sl__study_failure_modes(const sl_caseset *cs, const size_t *metric, size_t nm, const double *y,
                    const unsigned char *outcome, sl__study_modes *md);
void sl__study_modes_free(sl__study_modes *md);

#endif

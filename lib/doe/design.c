/* design.c — case sets: the designs turned into tables of parameter values.
 *
 * Every constructor checks its factors (distinct, existing parameters), each level against the
 * parameter's row, and the case count against max_cases before allocating, and leaves an empty
 * set behind on failure. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "steerlab/doe.h"
#include "steerlab/params.h"
#include "steerlab/study.h"

static const char *const kind_names[] = {
    [SL_DESIGN_GRID] = "grid",      [SL_DESIGN_OAT] = "oat", [SL_DESIGN_FACTORIAL] = "factorial",
    [SL_DESIGN_PB] = "plackett_burman", [SL_DESIGN_LHS] = "lhs", [SL_DESIGN_CASES] = "cases",
    [SL_DESIGN_MONTECARLO] = "montecarlo", [SL_DESIGN_MORRIS] = "morris",
    [SL_DESIGN_SOBOL] = "sobol",
};

const char *sl_design_kind_name(sl_design_kind kind)
{
    return (unsigned)kind < SL_COUNT(kind_names) ? kind_names[kind] : NULL;
}

int sl_design_kind_find(const char *name)
{
    for (size_t i = 0; i < SL_COUNT(kind_names); i++)
        if (strcmp(kind_names[i], name) == 0)
            return (int)i;
    return -1;
}

void sl_caseset_free(sl_caseset *cs)
{
    if (cs == NULL)
        return;
    free(cs->values);
    free(cs->coded);
    free(cs->varied);
    if (cs->study)
        free(cs->study->unit);
    free(cs->study);
    memset(cs, 0, sizeof *cs);
}

void sl_caseset_apply(const sl_caseset *cs, size_t i, const double *base, size_t nparams,
                      double *out)
{
    memcpy(out, base, nparams * sizeof *out);
    for (size_t j = 0; j < cs->nfactors; j++)
        out[cs->param[j]] = cs->values[i * cs->nfactors + j];
}

/* Common start: factor list checks and the header of the set. */
static int begin(sl_caseset *cs, sl_design_kind kind, const sl_model *m, const double *base,
                 size_t nfactors, const size_t *params, sl_error *err)
{
    memset(cs, 0, sizeof *cs);
    if (nfactors < 1 || nfactors > SL_DOE_MAX_FACTORS)
        return sl_error_set(err, SL_EPARAM, "factors",
                            "a %s design needs 1 to %d factors, not %zu",
                            sl_design_kind_name(kind), SL_DOE_MAX_FACTORS, nfactors);
    for (size_t j = 0; j < nfactors; j++) {
        if (params[j] >= m->nparams)
            return sl_error_set(err, SL_ENOTFOUND, "factors",
                                "factor %zu: parameter index %zu does not exist in model %s", j,
                                params[j], m->name);
        for (size_t i = 0; i < j; i++)
            if (params[i] == params[j])
                return sl_error_set(err, SL_EPARAM, m->params[params[j]].name,
                                    "parameter %s appears twice among the factors",
                                    m->params[params[j]].name);
        cs->param[j] = params[j];
        cs->base[j] = base[params[j]];
        cs->low[j] = INFINITY;
        cs->high[j] = -INFINITY;
    }
    cs->kind = kind;
    cs->nfactors = nfactors;
    return 0;
}

static int check_level(const sl_model *m, size_t param, double v, sl_error *err)
{
    return sl_param_check(&m->params[param], v, err);
}

static int too_many(sl_caseset *cs, double n, size_t max_cases, sl_error *err)
{
    size_t limit = max_cases ? max_cases : SL_DOE_MAX_CASES;
    if (limit > SL_DOE_MAX_CASES)
        limit = SL_DOE_MAX_CASES;
    if (n > (double)limit)
        return sl_error_set(err, SL_ELIMIT, "design",
                            "the %s design has %.0f cases; the limit is %zu",
                            sl_design_kind_name(cs->kind), n, limit);
    return 0;
}

/* Allocates the value table (and the coded / varied tables when asked). */
static int alloc_tables(sl_caseset *cs, size_t ncases, int coded, int varied, sl_error *err)
{
    cs->values = malloc((ncases ? ncases : 1) * cs->nfactors * sizeof *cs->values);
    if (coded)
        cs->coded = malloc((ncases ? ncases : 1) * cs->nfactors);
    if (varied)
        cs->varied = malloc((ncases ? ncases : 1) * sizeof *cs->varied);
    if (cs->values == NULL || (coded && cs->coded == NULL) || (varied && cs->varied == NULL)) {
        sl_caseset_free(cs);
        return sl_error_set(err, SL_ENOMEM, "design", "out of memory for %zu cases", ncases);
    }
    cs->ncases = ncases;
    return 0;
}

/* Widens low/high to cover every value of the table. */
static void spans(sl_caseset *cs)
{
    for (size_t i = 0; i < cs->ncases; i++)
        for (size_t j = 0; j < cs->nfactors; j++) {
            double v = cs->values[i * cs->nfactors + j];
            if (v < cs->low[j])
                cs->low[j] = v;
            if (v > cs->high[j])
                cs->high[j] = v;
        }
}

static int check_levels(const sl_model *m, const size_t *params, size_t nfactors,
                        const double *const *levels, const size_t *nlevels, sl_error *err)
{
    for (size_t j = 0; j < nfactors; j++) {
        if (nlevels[j] < 1 || nlevels[j] > SL_DOE_MAX_LEVELS)
            return sl_error_set(err, SL_EPARAM, m->params[params[j]].name,
                                "%s: 1 to %d levels are allowed, not %zu",
                                m->params[params[j]].name, SL_DOE_MAX_LEVELS, nlevels[j]);
        for (size_t l = 0; l < nlevels[j]; l++) {
            int rc = check_level(m, params[j], levels[j][l], err);
            if (rc != 0)
                return rc;
        }
    }
    return 0;
}

int sl_caseset_grid(sl_caseset *cs, const sl_model *m, const double *base, size_t nfactors,
                    const size_t *params, const double *const *levels, const size_t *nlevels,
                    size_t max_cases, sl_error *err)
{
    int rc = begin(cs, SL_DESIGN_GRID, m, base, nfactors, params, err);
    if (rc == 0)
        rc = check_levels(m, params, nfactors, levels, nlevels, err);
    double n = 1;
    for (size_t j = 0; rc == 0 && j < nfactors; j++)
        n *= (double)nlevels[j];
    if (rc == 0)
        rc = too_many(cs, n, max_cases, err);
    if (rc == 0)
        rc = alloc_tables(cs, (size_t)n, 0, 0, err);
    if (rc != 0) {
        memset(cs, 0, sizeof *cs);
        return rc;
    }
    /* Mixed-radix counting, last factor fastest (like nested loops in factor order). */
    for (size_t i = 0; i < cs->ncases; i++) {
        size_t rest = i;
        for (size_t j = nfactors; j-- > 0;) {
            cs->values[i * nfactors + j] = levels[j][rest % nlevels[j]];
            rest /= nlevels[j];
        }
    }
    spans(cs);
    return 0;
}

int sl_caseset_oat(sl_caseset *cs, const sl_model *m, const double *base, size_t nfactors,
                   const size_t *params, const double *const *levels, const size_t *nlevels,
                   size_t max_cases, sl_error *err)
{
    int rc = begin(cs, SL_DESIGN_OAT, m, base, nfactors, params, err);
    if (rc == 0)
        rc = check_levels(m, params, nfactors, levels, nlevels, err);
    double n = 1;
    for (size_t j = 0; rc == 0 && j < nfactors; j++)
        n += (double)nlevels[j];
    if (rc == 0)
        rc = too_many(cs, n, max_cases, err);
    if (rc == 0)
        rc = alloc_tables(cs, (size_t)n, 0, 1, err);
    if (rc != 0) {
        memset(cs, 0, sizeof *cs);
        return rc;
    }
    size_t i = 0;
    for (size_t j = 0; j < nfactors; j++)
        cs->values[j] = cs->base[j];
    cs->varied[i++] = -1;
    for (size_t f = 0; f < nfactors; f++)
        for (size_t l = 0; l < nlevels[f]; l++, i++) {
            for (size_t j = 0; j < nfactors; j++)
                cs->values[i * nfactors + j] = j == f ? levels[f][l] : cs->base[j];
            cs->varied[i] = (long)f;
        }
    spans(cs);
    return 0;
}

/* The two 2-level designs share this: coded matrix → values. */
static int two_level(sl_caseset *cs, const sl_model *m, const double *low, const double *high,
                     sl_error *err)
{
    for (size_t j = 0; j < cs->nfactors; j++) {
        const char *name = m->params[cs->param[j]].name;
        int rc = check_level(m, cs->param[j], low[j], err);
        if (rc == 0)
            rc = check_level(m, cs->param[j], high[j], err);
        if (rc != 0)
            return rc;
        if (!(low[j] < high[j]))
            return sl_error_set(err, SL_EPARAM, name,
                                "%s: the low level %g must be below the high level %g", name,
                                low[j], high[j]);
    }
    for (size_t i = 0; i < cs->ncases; i++)
        for (size_t j = 0; j < cs->nfactors; j++) {
            size_t at = i * cs->nfactors + j;
            cs->values[at] = cs->coded[at] > 0 ? high[j] : low[j];
        }
    for (size_t j = 0; j < cs->nfactors; j++)
        cs->low[j] = low[j], cs->high[j] = high[j];
    return 0;
}

int sl_caseset_factorial(sl_caseset *cs, const sl_model *m, const double *base,
                         size_t nfactors, const size_t *params, const double *low,
                         const double *high, size_t max_cases, sl_error *err)
{
    int rc = begin(cs, SL_DESIGN_FACTORIAL, m, base, nfactors, params, err);
    if (rc == 0 && nfactors > 20)
        rc = sl_error_set(err, SL_ELIMIT, "factors",
                          "a 2-level full factorial of %zu factors has 2^%zu cases; at most 20 "
                          "factors",
                          nfactors, nfactors);
    if (rc == 0)
        rc = too_many(cs, ldexp(1, (int)nfactors), max_cases, err);
    if (rc == 0)
        rc = alloc_tables(cs, (size_t)1 << nfactors, 1, 0, err);
    if (rc == 0 && (rc = sl_doe_factorial2_matrix(nfactors, cs->coded, err)) == 0)
        rc = two_level(cs, m, low, high, err);
    if (rc != 0)
        sl_caseset_free(cs);
    return rc;
}

int sl_caseset_pb(sl_caseset *cs, const sl_model *m, const double *base, size_t nfactors,
                  const size_t *params, const double *low, const double *high, size_t runs,
                  size_t max_cases, sl_error *err)
{
    int rc = begin(cs, SL_DESIGN_PB, m, base, nfactors, params, err);
    if (rc == 0 && runs == 0 && (runs = sl_doe_pb_runs_for(nfactors)) == 0)
        rc = sl_error_set(err, SL_EPARAM, "factors",
                          "%zu factors: the largest Plackett-Burman design offered has %d runs",
                          nfactors, SL_DOE_PB_MAX_RUNS);
    if (rc == 0)
        rc = too_many(cs, (double)runs, max_cases, err);
    if (rc == 0)
        rc = alloc_tables(cs, runs, 1, 0, err);
    if (rc == 0 && (rc = sl_doe_pb_matrix(runs, nfactors, cs->coded, err)) == 0)
        rc = two_level(cs, m, low, high, err);
    if (rc != 0)
        sl_caseset_free(cs);
    return rc;
}

int sl_caseset_lhs(sl_caseset *cs, const sl_model *m, const double *base, size_t nfactors,
                   const size_t *params, const double *low, const double *high,
                   size_t samples, uint64_t seed, size_t max_cases, sl_error *err)
{
    int rc = begin(cs, SL_DESIGN_LHS, m, base, nfactors, params, err);
    for (size_t j = 0; rc == 0 && j < nfactors; j++) {
        const char *name = m->params[params[j]].name;
        if ((rc = check_level(m, params[j], low[j], err)) == 0 &&
            (rc = check_level(m, params[j], high[j], err)) == 0 && !(low[j] < high[j]))
            rc = sl_error_set(err, SL_EPARAM, name,
                              "%s: the range [%g, %g] of a Latin hypercube must not be empty",
                              name, low[j], high[j]);
    }
    if (rc == 0 && samples < 2)
        rc = sl_error_set(err, SL_EPARAM, "samples",
                          "samples = %zu: a Latin hypercube needs at least 2", samples);
    if (rc == 0)
        rc = too_many(cs, (double)samples, max_cases, err);
    if (rc == 0)
        rc = alloc_tables(cs, samples, 0, 0, err);
    if (rc == 0)
        rc = sl_doe_lhs_unit(samples, nfactors, seed, cs->values, err);
    if (rc != 0) {
        sl_caseset_free(cs);
        return rc;
    }
    for (size_t i = 0; i < samples; i++)
        for (size_t j = 0; j < nfactors; j++) {
            double *v = &cs->values[i * nfactors + j];
            const sl_param *p = &m->params[params[j]];
            if (p->kind == SL_REAL) {
                *v = low[j] + *v * (high[j] - low[j]);
            } else {
                double w = low[j] + floor(*v * (high[j] - low[j] + 1));
                *v = w > high[j] ? high[j] : w;
            }
        }
    for (size_t j = 0; j < nfactors; j++)
        cs->low[j] = low[j], cs->high[j] = high[j];
    cs->seed = seed;
    return 0;
}

int sl_caseset_list(sl_caseset *cs, const sl_model *m, const double *base, size_t nfactors,
                    const size_t *params, const double *values, size_t ncases,
                    size_t max_cases, sl_error *err)
{
    int rc = begin(cs, SL_DESIGN_CASES, m, base, nfactors, params, err);
    if (rc == 0 && ncases < 1)
        rc = sl_error_set(err, SL_EPARAM, "cases", "the case list is empty");
    if (rc == 0)
        rc = too_many(cs, (double)ncases, max_cases, err);
    for (size_t i = 0; rc == 0 && i < ncases; i++)
        for (size_t j = 0; rc == 0 && j < nfactors; j++)
            rc = check_level(m, params[j], values[i * nfactors + j], err);
    if (rc == 0)
        rc = alloc_tables(cs, ncases, 0, 0, err);
    if (rc != 0) {
        memset(cs, 0, sizeof *cs);
        return rc;
    }
    memcpy(cs->values, values, ncases * nfactors * sizeof *values);
    spans(cs);
    return 0;
}

/* sweep_spec.c — sweep specs and sweep result documents read from JSON (cJSON, through
 * lib/core/json_util.h). A spec's "base" and "output" go through the run request's builder
 * (request_json.h), so they are judged, and worded, exactly like a run request's.
 *
 * The spec format is documented in steerlab/sweep.h and lib/doe/README.md. Every rejection
 * names the key (sl_error.param) and says what was expected. Unknown keys are refused with the
 * allowed names, so a typo ("sample" for "samples") never silently falls back to a default. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "calib_int.h"
#include "json_util.h"
#include "request_json.h"
#include "staged.h"
#include "study_spec.h"
#include "sweep_spec.h"
#include "steerlab/params.h"
#include "steerlab/registry.h"
#include "steerlab/run.h"

/* One level of parameter p: a number, or for a choice its option name. Range checks are left
 * to the case-set constructors (one place). */
static int level_value(const sl_model *m, size_t p, const cJSON *item, double *out,
                       sl_error *err)
{
    const sl_param *row = &m->params[p];
    if (cJSON_IsString(item)) {
        if (row->kind != SL_CHOICE)
            return sl_error_set(err, SL_EPARSE, row->name, "%s: levels must be numbers, not '%s'",
                                row->name, item->valuestring);
        double tmp[SL_MAX_PARAMS];
        memset(tmp, 0, sizeof tmp);
        int rc = sl_params_set_text(m, tmp, row->name, item->valuestring, err);
        if (rc == 0)
            *out = tmp[p];
        return rc;
    }
    return sl__json_number(item, row->name, out, err);
}

/* The factor's parameter index (unknown names get the closest ones). */
static int factor_param(const sl_model *m, const char *name, size_t *out, sl_error *err)
{
    int i = sl_param_index(m, name);
    if (i < 0)
        return sl_name_unknown(m, SL_NAME_PARAM, name, err);
    *out = (size_t)i;
    return 0;
}

/* Per-factor levels while a design is read; freed by free_levels. */
typedef struct factor_levels {
    size_t nf;
    size_t param[SL_DOE_MAX_FACTORS];
    double *levels[SL_DOE_MAX_FACTORS];
    size_t nlevels[SL_DOE_MAX_FACTORS];
    double low[SL_DOE_MAX_FACTORS], high[SL_DOE_MAX_FACTORS];
} factor_levels;

static void free_levels(factor_levels *f)
{
    for (size_t j = 0; j < f->nf; j++)
        free(f->levels[j]);
    f->nf = 0;
}

/* An array of levels into a fresh buffer. */
static int array_levels(const sl_model *m, size_t p, const cJSON *arr, double **out, size_t *n,
                        sl_error *err)
{
    size_t count = (size_t)cJSON_GetArraySize(arr);
    const char *name = m->params[p].name;
    if (count < 1 || count > SL_DOE_MAX_LEVELS)
        return sl_error_set(err, SL_EPARAM, name, "%s: give 1 to %d levels, not %zu", name,
                            SL_DOE_MAX_LEVELS, count);
    double *v = malloc(count * sizeof *v);
    if (v == NULL)
        return sl_error_set(err, SL_ENOMEM, name, "out of memory reading the levels of %s",
                            name);
    size_t k = 0;
    for (const cJSON *e = arr->child; e; e = e->next) {
        int rc = level_value(m, p, e, &v[k++], err);
        if (rc != 0) {
            free(v);
            return rc;
        }
    }
    *out = v;
    *n = count;
    return 0;
}

/* `steps` evenly spaced levels from a to b inclusive (the ends exact). */
static int even_levels(const char *name, double a, double b, double steps, double **out,
                       size_t *n, sl_error *err)
{
    size_t s = (size_t)steps;
    double *v = malloc(s * sizeof *v);
    if (v == NULL)
        return sl_error_set(err, SL_ENOMEM, name, "out of memory for the levels of %s", name);
    for (size_t k = 0; k < s; k++)
        v[k] = k + 1 == s ? b : a + (b - a) * (double)k / (double)(s - 1);
    *out = v;
    *n = s;
    return 0;
}

/* One-at-a-time factor: [levels…] | {"min","max","steps"} | {"delta","steps"} | {"rel","steps"}. */
static int oat_factor(const sl_model *m, size_t p, const double *base, const cJSON *item,
                      double **out, size_t *n, sl_error *err)
{
    const char *name = m->params[p].name;
    if (cJSON_IsArray(item))
        return array_levels(m, p, item, out, n, err);
    if (!cJSON_IsObject(item))
        return sl_error_set(err, SL_EPARSE, name,
                            "%s: give a list of levels or {\"min\",\"max\",\"steps\"}, "
                            "{\"delta\",\"steps\"} or {\"rel\",\"steps\"}",
                            name);
    static const char *const keys[] = {"min", "max", "steps", "delta", "rel", NULL};
    int rc = sl__json_check_keys(item, name, keys, err);
    if (rc != 0)
        return rc;
    const cJSON *mn = sl__json_get(item, "min"), *mx = sl__json_get(item, "max"), *st = sl__json_get(item, "steps");
    const cJSON *dl = sl__json_get(item, "delta"), *rl = sl__json_get(item, "rel");
    double steps = 0, a = 0, b = 0, d = 0;
    if (st == NULL)
        return sl_error_set(err, SL_EPARSE, name, "%s: \"steps\" (number of levels) is missing",
                            name);
    if ((rc = sl__json_whole(st, "steps", 2, SL_DOE_MAX_LEVELS, &steps, err)))
        return rc;
    int forms = (mn || mx) + (dl != NULL) + (rl != NULL);
    if (forms != 1)
        return sl_error_set(err, SL_EPARSE, name,
                            "%s: give exactly one of min+max, delta or rel", name);
    if (mn || mx) {
        if (!mn || !mx)
            return sl_error_set(err, SL_EPARSE, name, "%s: both \"min\" and \"max\" are needed",
                                name);
        if ((rc = sl__json_number(mn, "min", &a, err)) || (rc = sl__json_number(mx, "max", &b, err)))
            return rc;
    } else if (dl) {
        if ((rc = sl__json_number(dl, "delta", &d, err)))
            return rc;
        a = base[p] - d, b = base[p] + d;
    } else {
        if ((rc = sl__json_number(rl, "rel", &d, err)))
            return rc;
        a = base[p] * (1 - d), b = base[p] * (1 + d);
        if (a > b) {
            double t = a;
            a = b, b = t;
        }
    }
    if (!(a < b))
        return sl_error_set(err, SL_EPARAM, name, "%s: the range %g to %g is empty", name, a, b);
    return even_levels(name, a, b, steps, out, n, err);
}

/* Two-level factor: [low, high] | {"low","high"} | {"delta"} | {"rel"}; lhs: [min, max] |
 * {"min","max"}. */
static int range_factor(const sl_model *m, size_t p, const double *base, const cJSON *item,
                        int lhs, double *low, double *high, sl_error *err)
{
    const char *name = m->params[p].name;
    int rc;
    if (cJSON_IsArray(item)) {
        if (cJSON_GetArraySize(item) != 2)
            return sl_error_set(err, SL_EPARSE, name, "%s: give exactly two values [%s, %s]",
                                name, lhs ? "min" : "low", lhs ? "max" : "high");
        if ((rc = level_value(m, p, item->child, low, err)) ||
            (rc = level_value(m, p, item->child->next, high, err)))
            return rc;
        return 0;
    }
    if (!cJSON_IsObject(item))
        return sl_error_set(err, SL_EPARSE, name,
                            lhs ? "%s: give [min, max] or {\"min\",\"max\"}"
                                : "%s: give [low, high], {\"low\",\"high\"}, {\"delta\"} or "
                                  "{\"rel\"}",
                            name);
    static const char *const two[] = {"low", "high", "delta", "rel", NULL};
    static const char *const mm[] = {"min", "max", NULL};
    if ((rc = sl__json_check_keys(item, name, lhs ? mm : two, err)))
        return rc;
    const cJSON *a = sl__json_get(item, lhs ? "min" : "low"), *b = sl__json_get(item, lhs ? "max" : "high");
    const cJSON *dl = lhs ? NULL : sl__json_get(item, "delta"), *rl = lhs ? NULL : sl__json_get(item, "rel");
    int forms = (a || b) + (dl != NULL) + (rl != NULL);
    if (forms != 1)
        return sl_error_set(err, SL_EPARSE, name,
                            lhs ? "%s: give \"min\" and \"max\""
                                : "%s: give exactly one of low+high, delta or rel",
                            name);
    double d = 0;
    if (a || b) {
        if (!a || !b)
            return sl_error_set(err, SL_EPARSE, name, "%s: both ends of the range are needed",
                                name);
        if ((rc = level_value(m, p, a, low, err)) || (rc = level_value(m, p, b, high, err)))
            return rc;
    } else if (dl) {
        if ((rc = sl__json_number(dl, "delta", &d, err)))
            return rc;
        *low = base[p] - d, *high = base[p] + d;
    } else {
        if ((rc = sl__json_number(rl, "rel", &d, err)))
            return rc;
        *low = base[p] * (1 - d), *high = base[p] * (1 + d);
        if (*low > *high) {
            double t = *low;
            *low = *high, *high = t;
        }
    }
    return 0;
}

/* The "factors" object of a design into f (parameter indices in document order). */
static int read_factors(const sl_model *m, const double *base, const cJSON *design,
                        sl_design_kind kind, factor_levels *f, sl_error *err)
{
    const cJSON *fs = sl__json_get(design, "factors");
    if (fs == NULL)
        return sl_error_set(err, SL_EPARSE, "factors", "design.factors is missing");
    if (!cJSON_IsObject(fs) || fs->child == NULL)
        return sl_error_set(err, SL_EPARSE, "factors",
                            "design.factors must be a non-empty object {\"parameter\": levels}");
    for (const cJSON *c = fs->child; c; c = c->next) {
        if (f->nf >= SL_DOE_MAX_FACTORS)
            return sl_error_set(err, SL_ELIMIT, "factors", "more than %d factors",
                                SL_DOE_MAX_FACTORS);
        size_t p = 0;
        int rc = factor_param(m, c->string, &p, err);
        if (rc != 0)
            return rc;
        size_t j = f->nf;
        f->param[j] = p;
        f->levels[j] = NULL;
        f->nf++;
        switch (kind) {
        case SL_DESIGN_GRID:
            if (!cJSON_IsArray(c))
                return sl_error_set(err, SL_EPARSE, c->string,
                                    "%s: a grid factor is a list of values", c->string);
            rc = array_levels(m, p, c, &f->levels[j], &f->nlevels[j], err);
            break;
        case SL_DESIGN_OAT:
            rc = oat_factor(m, p, base, c, &f->levels[j], &f->nlevels[j], err);
            break;
        default:
            rc = range_factor(m, p, base, c, kind == SL_DESIGN_LHS, &f->low[j], &f->high[j],
                              err);
        }
        if (rc != 0)
            return rc;
    }
    return 0;
}

/* An explicit case list: factors are every parameter any case sets, in order of first use;
 * a case that leaves one out keeps its base value. */
static int read_cases(const sl_model *m, const double *base, const cJSON *design,
                      size_t max_cases, sl_caseset *cs, sl_error *err)
{
    const cJSON *list = sl__json_get(design, "cases");
    if (list == NULL || !cJSON_IsArray(list))
        return sl_error_set(err, SL_EPARSE, "cases",
                            "design.cases must be a list of parameter objects");
    size_t n = (size_t)cJSON_GetArraySize(list);
    size_t limit = max_cases ? max_cases : SL_DOE_MAX_CASES;
    if (n > limit)
        return sl_error_set(err, SL_ELIMIT, "design", "the case list has %zu cases; the limit "
                                                      "is %zu", n, limit);
    size_t param[SL_DOE_MAX_FACTORS], nf = 0;
    for (const cJSON *c = list->child; c; c = c->next) {
        if (!cJSON_IsObject(c))
            return sl_error_set(err, SL_EPARSE, "cases", "each case must be an object");
        for (const cJSON *k = c->child; k; k = k->next) {
            size_t p = 0;
            int rc = factor_param(m, k->string, &p, err);
            if (rc != 0)
                return rc;
            size_t j = 0;
            while (j < nf && param[j] != p)
                j++;
            if (j == nf) {
                if (nf >= SL_DOE_MAX_FACTORS)
                    return sl_error_set(err, SL_ELIMIT, "cases", "more than %d factors",
                                        SL_DOE_MAX_FACTORS);
                param[nf++] = p;
            }
        }
    }
    if (nf == 0)
        return sl_error_set(err, SL_EPARAM, "cases",
                            "the cases set no parameter (an empty list, or only {})");
    double *values = malloc(n * nf * sizeof *values);
    if (values == NULL)
        return sl_error_set(err, SL_ENOMEM, "cases", "out of memory for %zu cases", n);
    size_t i = 0;
    int rc = 0;
    for (const cJSON *c = list->child; c && rc == 0; c = c->next, i++) {
        double tmp[SL_MAX_PARAMS];
        memcpy(tmp, base, m->nparams * sizeof *tmp);
        rc = sl__json_apply_params_object(m, c, tmp, err);
        for (size_t j = 0; rc == 0 && j < nf; j++)
            values[i * nf + j] = tmp[param[j]];
    }
    if (rc == 0)
        rc = sl_caseset_list(cs, m, base, nf, param, values, n, max_cases, err);
    free(values);
    return rc;
}

static int read_design(const sl_model *m, const double *base, const size_t *metrics,
                       size_t nmetrics, const cJSON *design, size_t max_cases, sl_caseset *cs,
                       sl_error *err)
{
    if (design == NULL)
        return sl_error_set(err, SL_EPARSE, "design", "missing \"design\"");
    if (!cJSON_IsObject(design))
        return sl_error_set(err, SL_EPARSE, "design", "design must be an object");
    const cJSON *type = sl__json_get(design, "type");
    if (type == NULL || !cJSON_IsString(type))
        return sl_error_set(err, SL_EPARSE, "type",
                            "design.type must be one of grid, oat, factorial, plackett_burman, "
                            "lhs, cases, montecarlo, morris, sobol, staged");
    int kind = sl_design_kind_find(type->valuestring);
    if (kind < 0)
        return sl_error_set(err, SL_EPARSE, "type",
                            "unknown design type '%s'; one of grid, oat, factorial, "
                            "plackett_burman, lhs, cases, montecarlo, morris, sobol, staged",
                            type->valuestring);
    if (sl_design_is_study((sl_design_kind)kind)) /* lib/run/study_spec.c */
        return sl__study_read_design(m, base, metrics, nmetrics, design, (sl_design_kind)kind,
                                     max_cases, cs, err);
    static const char *const k_plain[] = {"type", "factors", NULL};
    static const char *const k_pb[] = {"type", "factors", "runs", NULL};
    static const char *const k_lhs[] = {"type", "factors", "samples", "seed", NULL};
    static const char *const k_cases[] = {"type", "cases", NULL};
    const char *const *allowed = kind == SL_DESIGN_PB    ? k_pb
                                 : kind == SL_DESIGN_LHS ? k_lhs
                                 : kind == SL_DESIGN_CASES ? k_cases
                                                           : k_plain;
    int rc = sl__json_check_keys(design, "design", allowed, err);
    if (rc != 0)
        return rc;
    if (kind == SL_DESIGN_CASES)
        return read_cases(m, base, design, max_cases, cs, err);

    factor_levels *f = calloc(1, sizeof *f);
    if (f == NULL)
        return sl_error_set(err, SL_ENOMEM, "design", "out of memory reading the design");
    rc = read_factors(m, base, design, (sl_design_kind)kind, f, err);
    if (rc != 0)
        goto done;
    switch ((sl_design_kind)kind) {
    case SL_DESIGN_GRID:
        rc = sl_caseset_grid(cs, m, base, f->nf, f->param, (const double *const *)f->levels,
                             f->nlevels, max_cases, err);
        break;
    case SL_DESIGN_OAT:
        rc = sl_caseset_oat(cs, m, base, f->nf, f->param, (const double *const *)f->levels,
                            f->nlevels, max_cases, err);
        break;
    case SL_DESIGN_FACTORIAL:
        rc = sl_caseset_factorial(cs, m, base, f->nf, f->param, f->low, f->high, max_cases,
                                  err);
        break;
    case SL_DESIGN_PB: {
        double runs = 0;
        const cJSON *r = sl__json_get(design, "runs");
        if (r && (rc = sl__json_whole(r, "runs", 4, SL_DOE_PB_MAX_RUNS, &runs, err)))
            break;
        rc = sl_caseset_pb(cs, m, base, f->nf, f->param, f->low, f->high, (size_t)runs,
                           max_cases, err);
        break;
    }
    case SL_DESIGN_LHS: {
        double samples = 0, seed = 1;
        const cJSON *s = sl__json_get(design, "samples"), *sd = sl__json_get(design, "seed");
        if (s == NULL) {
            rc = sl_error_set(err, SL_EPARSE, "samples", "design.samples is missing");
            break;
        }
        if ((rc = sl__json_whole(s, "samples", 2, SL_DOE_MAX_CASES, &samples, err)))
            break;
        if (sd && (rc = sl__json_whole(sd, "seed", 0, 9007199254740992.0, &seed, err)))
            break;
        rc = sl_caseset_lhs(cs, m, base, f->nf, f->param, f->low, f->high, (size_t)samples,
                            (uint64_t)seed, max_cases, err);
        break;
    }
    default:
        rc = sl_error_set(err, SL_EPARSE, "type", "unhandled design type");
    }
done:
    free_levels(f);
    free(f);
    return rc;
}

static int read_metrics(const sl_model *m, const cJSON *list, sl_sweep_spec *spec,
                        sl_error *err)
{
    if (list == NULL) {
        spec->nmetrics = m->nmetrics;
        for (size_t r = 0; r < m->nmetrics; r++)
            spec->metrics[r] = r;
        return 0;
    }
    if (!cJSON_IsArray(list) || list->child == NULL)
        return sl_error_set(err, SL_EPARSE, "metrics",
                            "metrics must be a non-empty list of metric names");
    for (const cJSON *c = list->child; c; c = c->next) {
        if (!cJSON_IsString(c))
            return sl_error_set(err, SL_EPARSE, "metrics", "metrics must hold names (strings)");
        int r = sl_metric_index(m, c->valuestring);
        if (r < 0)
            return sl_name_unknown(m, SL_NAME_METRIC, c->valuestring, err);
        for (size_t k = 0; k < spec->nmetrics; k++)
            if (spec->metrics[k] == (size_t)r)
                return sl_error_set(err, SL_EPARSE, c->valuestring,
                                    "metric '%s' is listed twice", c->valuestring);
        spec->metrics[spec->nmetrics++] = (size_t)r;
    }
    return 0;
}

/* A parsed spec tree into spec (text included). */
static int read_spec(const cJSON *root, sl_model_lookup find, size_t max_cases,
                     sl_sweep_spec *spec, sl_error *err)
{
    if (!cJSON_IsObject(root))
        return sl_error_set(err, SL_EPARSE, "", "a sweep spec must be a JSON object");
    static const char *const keys[] = {"model",  "base",      "inputs", "design", "metrics",
                                       "output", "calibrate", NULL};
    int rc = sl__json_check_keys(root, "the sweep spec", keys, err);
    if (rc != 0)
        return rc;
    const cJSON *model = sl__json_get(root, "model");
    if (model == NULL || !cJSON_IsString(model))
        return sl_error_set(err, SL_EPARSE, "model", "\"model\" (a model name) is missing");
    spec->model = (find ? find : sl_model_find)(model->valuestring);
    if (spec->model == NULL)
        return sl_error_set(err, SL_ENOTFOUND, "model", "unknown model '%s'",
                            model->valuestring);
    const sl_model *m = spec->model;
    /* "base" and "output" are read like a run request's "params" and "output". */
    static const char *const output_keys[] = {"duration_s", "sample_rate_hz", "rtol", "atol",
                                              "max_steps", "max_wall_s", NULL};
    sl_request *r = malloc(sizeof *r);
    if (r == NULL)
        return sl_error_set(err, SL_ENOMEM, "", "out of memory for a sweep spec");
    const cJSON *base = sl__json_get(root, "base"), *output = sl__json_get(root, "output");
    const cJSON *inputs = sl__json_get(root, "inputs");
    rc = sl_request_begin(r, NULL, m, err);
    if (rc == 0 && base)
        rc = sl__request_params_object(r, base, "base", 1, err);
    if (rc == 0 && inputs) /* every case runs with the same tables (shared, read-only) */
        rc = sl__request_inputs_object(r, inputs, err);
    if (rc == 0 && output)
        rc = sl__request_output_object(r, output, output_keys, err);
    if (rc == 0)
        rc = sl_request_finish(r, NULL, err);
    if (rc == 0) {
        memcpy(spec->base, r->params, sizeof spec->base);
        spec->opt = r->opt;
        spec->inputs = r->inputs; /* the spec takes the request's reference */
    } else {
        sl_request_release(r);
    }
    free(r);
    if (rc != 0)
        return rc;
    if ((rc = read_metrics(m, sl__json_get(root, "metrics"), spec, err)))
        return rc;
    if (sl__staged_is(root)) { /* lib/run/staged.c: screen now, then read the derived spec */
        cJSON *derived = NULL;
        if ((rc = sl__staged_derive(root, find, max_cases, &derived, err)))
            return rc;
        sl_input_set_release(spec->inputs); /* the derived spec carries the same tables */
        memset(spec, 0, sizeof *spec);
        rc = read_spec(derived, find, max_cases, spec, err);
        cJSON_Delete(derived);
        return rc;
    }
    const cJSON *calibrate = sl__json_get(root, "calibrate");
    if (calibrate && sl__json_get(root, "design"))
        return sl_error_set(err, SL_EPARSE, "calibrate",
                            "a spec has either \"design\" (a sweep) or \"calibrate\" (a "
                            "calibration), not both");
    if (calibrate)
        rc = sl__calib_spec_read(calibrate, spec, err);
    else
        rc = read_design(m, spec->base, spec->metrics, spec->nmetrics, sl__json_get(root, "design"),
                         max_cases, &spec->cases, err);
    if (rc != 0)
        return rc;
    char *text = cJSON_PrintUnformatted(root);
    if (text == NULL)
        return sl_error_set(err, SL_ENOMEM, "", "out of memory printing the spec");
    spec->text = strdup(text);
    cJSON_free(text);
    if (spec->text == NULL)
        return sl_error_set(err, SL_ENOMEM, "", "out of memory printing the spec");
    return 0;
}

void sl_sweep_spec_free(sl_sweep_spec *spec)
{
    if (spec == NULL)
        return;
    sl_caseset_free(&spec->cases);
    sl__calib_spec_free(spec->calib);
    sl_input_set_release(spec->inputs);
    free(spec->text);
    free(spec);
}

static int parse_tree(const cJSON *root, sl_model_lookup find, size_t max_cases,
                      sl_sweep_spec **out, sl_error *err)
{
    *out = NULL;
    sl_sweep_spec *spec = calloc(1, sizeof *spec);
    if (spec == NULL)
        return sl_error_set(err, SL_ENOMEM, "", "out of memory for a sweep spec");
    int rc = read_spec(root, find, max_cases, spec, err);
    if (rc != 0) {
        sl_sweep_spec_free(spec);
        return rc;
    }
    *out = spec;
    return 0;
}

int sl_sweep_spec_parse(const char *buf, size_t len, sl_model_lookup find, size_t max_cases,
                        sl_sweep_spec **out, sl_error *err)
{
    *out = NULL;
    cJSON *root;
    int rc = sl__json_parse(buf, len, &root, err);
    if (rc != 0)
        return rc;
    rc = parse_tree(root, find, max_cases, out, err);
    cJSON_Delete(root);
    return rc;
}

/* ---- Result documents (for merging shards) ------------------------------------------------ */

void sl__doc_free(sl__doc *doc)
{
    if (doc == NULL)
        return;
    sl_sweep_spec_free(doc->spec);
    free(doc->cases);
    free(doc->metric_store);
    memset(doc, 0, sizeof *doc);
}

static int status_of(const char *name, sl_case_status *out)
{
    for (int s = SL_CASE_PENDING; s <= SL_CASE_CANCELED; s++)
        if (strcmp(sl_case_status_name((sl_case_status)s), name) == 0) {
            *out = (sl_case_status)s;
            return 0;
        }
    return -1;
}

static int code_of(const char *name)
{
    for (int c = 0; c >= SL_EIO; c--)
        if (strcmp(sl_strerror(c), name) == 0)
            return c;
    return SL_ESOLVER;
}

static int read_error(const cJSON *e, sl_error *out, sl_error *err)
{
    const cJSON *code = sl__json_get(e, "code"), *msg = sl__json_get(e, "message"), *param = sl__json_get(e, "param");
    if (!cJSON_IsObject(e) || !cJSON_IsString(code) || !cJSON_IsString(msg))
        return sl_error_set(err, SL_EPARSE, "error",
                            "a failed case needs \"error\":{\"code\",\"message\"}");
    out->code = code_of(code->valuestring);
    snprintf(out->message, sizeof out->message, "%s", msg->valuestring);
    snprintf(out->param, sizeof out->param, "%s",
             cJSON_IsString(param) ? param->valuestring : "");
    return 0;
}

static int read_case(const cJSON *c, const sl_sweep_spec *spec, sl__doc_case *dc,
                     sl_error *err)
{
    static const char *const keys[] = {"case", "status", "params", "metrics", "error", NULL};
    int rc = 0;
    double idx = 0;
    if (!cJSON_IsObject(c))
        return sl_error_set(err, SL_EPARSE, "cases", "each case record must be an object");
    if ((rc = sl__json_check_keys(c, "a case record", keys, err)))
        return rc;
    const cJSON *ci = sl__json_get(c, "case"), *st = sl__json_get(c, "status"), *mt = sl__json_get(c, "metrics");
    if (ci == NULL || (rc = sl__json_whole(ci, "case", 0, (double)spec->cases.ncases - 1, &idx, err)))
        return rc ? rc : sl_error_set(err, SL_EPARSE, "case", "a case record has no \"case\"");
    dc->index = (size_t)idx;
    if (!cJSON_IsString(st) || status_of(st->valuestring, &dc->status) != 0)
        return sl_error_set(err, SL_EPARSE, "status", "case %zu: bad or missing status",
                            dc->index);
    sl_error_clear(&dc->error);
    const sl_model *m = spec->model;
    for (size_t r = 0; r < spec->nmetrics; r++)
        dc->metrics[r] = NAN;
    if (dc->status == SL_CASE_FAILED)
        return read_error(sl__json_get(c, "error"), &dc->error, err);
    if (dc->status != SL_CASE_OK)
        return 0;
    if (!cJSON_IsObject(mt))
        return sl_error_set(err, SL_EPARSE, "metrics", "case %zu: \"metrics\" is missing",
                            dc->index);
    for (size_t r = 0; r < spec->nmetrics; r++) {
        const char *name = m->metrics[spec->metrics[r]].name;
        const cJSON *v = sl__json_get(mt, name);
        if (v == NULL)
            return sl_error_set(err, SL_EPARSE, name, "case %zu: metric %s is missing",
                                dc->index, name);
        if (cJSON_IsNull(v))
            continue;
        if ((rc = sl__json_number(v, name, &dc->metrics[r], err)))
            return rc;
    }
    return 0;
}

int sl__doc_parse(const char *buf, size_t len, sl_model_lookup find, sl__doc *out,
                  sl_error *err)
{
    memset(out, 0, sizeof *out);
    cJSON *root;
    int rc = sl__json_parse(buf, len, &root, err);
    if (rc != 0)
        return rc;
    static const char *const keys[] = {"sweep", "spec", "factors", "progress", "cases",
                                       "analyses", NULL};
    const cJSON *sw, *shard, *state, *cases, *progress;
    if (!cJSON_IsObject(root)) {
        rc = sl_error_set(err, SL_EPARSE, "", "a sweep result must be a JSON object");
        goto done;
    }
    if ((rc = sl__json_check_keys(root, "a sweep result", keys, err)))
        goto done;
    if (sl__json_get(root, "spec") == NULL) {
        rc = sl_error_set(err, SL_EPARSE, "spec", "the result has no \"spec\"");
        goto done;
    }
    if ((rc = parse_tree(sl__json_get(root, "spec"), find, 0, &out->spec, err)))
        goto done;
    sw = sl__json_get(root, "sweep");
    shard = sw ? sl__json_get(sw, "shard") : NULL;
    state = sw ? sl__json_get(sw, "state") : NULL;
    if (!cJSON_IsObject(shard) || !cJSON_IsString(state)) {
        rc = sl_error_set(err, SL_EPARSE, "sweep", "the result has no sweep.shard / sweep.state");
        goto done;
    }
    double k = 0, n = 0;
    if ((rc = sl__json_whole(sl__json_get(shard, "index"), "shard.index", 1, 100000, &k, err)) ||
        (rc = sl__json_whole(sl__json_get(shard, "count"), "shard.count", 1, 100000, &n, err)))
        goto done;
    out->shard = (sl_shard){(size_t)k, (size_t)n};
    out->state = strcmp(state->valuestring, "done") == 0       ? SL_SWEEP_DONE
                 : strcmp(state->valuestring, "canceled") == 0 ? SL_SWEEP_CANCELED
                 : strcmp(state->valuestring, "running") == 0  ? SL_SWEEP_RUNNING
                                                               : SL_SWEEP_CREATED;
    progress = sl__json_get(root, "progress");
    out->elapsed_s = 0;
    if (cJSON_IsObject(progress) && cJSON_IsNumber(sl__json_get(progress, "elapsed_s")))
        out->elapsed_s = sl__json_get(progress, "elapsed_s")->valuedouble;
    cases = sl__json_get(root, "cases");
    if (!cJSON_IsArray(cases)) {
        rc = sl_error_set(err, SL_EPARSE, "cases", "the result has no \"cases\" list");
        goto done;
    }
    out->ncases = (size_t)cJSON_GetArraySize(cases);
    size_t nm = out->spec->nmetrics;
    out->cases = calloc(out->ncases ? out->ncases : 1, sizeof *out->cases);
    out->metric_store = calloc((out->ncases ? out->ncases : 1) * nm, sizeof *out->metric_store);
    if (out->cases == NULL || out->metric_store == NULL) {
        rc = sl_error_set(err, SL_ENOMEM, "cases", "out of memory for %zu cases", out->ncases);
        goto done;
    }
    size_t i = 0;
    for (const cJSON *c = cases->child; c; c = c->next, i++) {
        out->cases[i].metrics = &out->metric_store[i * nm];
        if ((rc = read_case(c, out->spec, &out->cases[i], err)))
            goto done;
    }
done:
    cJSON_Delete(root);
    if (rc != 0)
        sl__doc_free(out);
    return rc;
}

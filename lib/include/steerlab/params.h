/* steerlab/params.h — parameter vectors: defaults, setting by name, the one validation.
 *
 * A parameter vector is a plain double array of m->nparams entries in table order. Choices are
 * stored as their option index, integers as whole doubles. Every interface (CLI --set, JSON
 * documents, sweeps, DDS) goes through sl_params_set_text / sl_params_set_value and finally
 * sl_params_validate, so a value is judged the same way wherever it comes from. */
#ifndef STEERLAB_PARAMS_H
#define STEERLAB_PARAMS_H

#include "steerlab/model.h"

/* Writes every default into values[0 … m->nparams-1]. */
void sl_params_defaults(const sl_model *m, double *values);

/* Checks one value against row p: finite, whole for integers, a valid index for choices,
 * inside [min, max]. Returns 0 or SL_EPARAM with a message naming the parameter, the value and
 * the allowed range. */
int sl_param_check(const sl_param *p, double value, sl_error *err);

/* Sets parameter `name` from a number. Unknown name → SL_EPARSE with the closest valid names
 * in the message; bad value → SL_EPARAM (see sl_param_check). values is unchanged on error. */
int sl_params_set_value(const sl_model *m, double *values, const char *name, double value,
                        sl_error *err);

/* Sets parameter `name` from text, as typed on a command line: a number for real/integer
 * parameters ("abc", "1.5x", "" → SL_EPARSE naming the parameter), an option name or its index
 * for choices. values is unchanged on error. */
int sl_params_set_text(const sl_model *m, double *values, const char *name, const char *text,
                       sl_error *err);

/* Parses "NAME=VALUE" and applies it with sl_params_set_text. */
int sl_params_set_assignment(const sl_model *m, double *values, const char *assignment,
                             sl_error *err);

/* The one validation: every value checked by row, then the model's consistency check.
 * Returns 0 or the first failure. */
int sl_params_validate(const sl_model *m, const double *values, sl_error *err);

/* Writes up to `max` names of m's parameters closest to `name` (edit distance, at most about
 * half the length of `name`; a name containing `name` counts as close) into out, as
 * "a, b, c"; returns how many were written (0: nothing close). Used for "unknown parameter"
 * messages. */
size_t sl_params_closest(const sl_model *m, const char *name, char *out, size_t outlen,
                         size_t max);

/* Name of a choice value ("" if the row is not a choice or the index is out of range). */
const char *sl_param_choice_name(const sl_param *p, double value);

#endif

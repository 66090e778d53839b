/* steerlab/fmi.h — a model as an FMI 3.0 co-simulation FMU: the modelDescription.xml written
 * from the model's tables (lib/models/fmi_description.c), and the numbering both it and the
 * FMU binary (clients/fmu/) use.
 *
 * Variables, by value reference:
 *   0               `time`, the independent variable
 *   1 … nparams     the parameters in table order (causality parameter, variability fixed):
 *                   real ones as Float64 with unit, default, min and max; integer and choice
 *                   ones as Int32 (a choice as its option's index, the options listed in
 *                   the description)
 *   1000            `frame_rate_hz`, the FMU's frame clock (parameter, fixed; default 1000 Hz):
 *                   a communication step must be a whole number of its frames
 *   1001 … 1000+nch the channels in table order (causality output, variability continuous)
 * The instantiation token names the model and a hash of these tables, so a binary refuses a
 * description written for other tables. */
#ifndef STEERLAB_FMI_H
#define STEERLAB_FMI_H

#include "steerlab/buf.h"
#include "steerlab/model.h"

#define SL_FMI_VR_TIME 0u
#define SL_FMI_VR_PARAM0 1u      /* + parameter index */
#define SL_FMI_VR_FRAME_RATE 1000u
#define SL_FMI_DEFAULT_FRAME_RATE_HZ 1000.0
#define SL_FMI_VR_CHANNEL0 1001u /* + channel index */

/* The FMU's modelIdentifier (binary and C-symbol-safe name): "steerlab_<model>". */
void sl_fmi_model_identifier(char *out, size_t size, const sl_model *m);

/* "{steerlab:<model>:<16 hex digits>}", the hash over the parameter and channel tables. */
void sl_fmi_instantiation_token(char *out, size_t size, const sl_model *m);

/* The whole modelDescription.xml (UTF-8) appended to b; version is the generating tool's. */
void sl_fmi_model_description(sl_buf *b, const sl_model *m, const char *version);

#endif

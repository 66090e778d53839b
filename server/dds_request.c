/* dds_request.c — a RunRequest sample → sl_request (dds_request.h). */
#include "dds_request.h"

#include "steerlab/model.h" /* SL_COUNT */

static const char *or_empty(const char *s) { return s ? s : ""; }

int srv_dds_build_request(const steerlab_RunRequest *s, const sl_request_limits *limits,
                          sl_request *req, sl_error *err)
{
    int rc = sl_request_begin(req, or_empty(s->model), NULL, err);
    if (rc == 0 && s->preset && s->preset[0]) /* under the params, whatever the order */
        rc = sl_request_preset(req, s->preset, err);
    for (uint32_t i = 0; rc == 0 && i < s->params._length; i++) {
        const steerlab_Param *p = &s->params._buffer[i];
        const char *name = or_empty(p->name);
        rc = p->text && p->text[0] ? sl_request_param_text(req, name, p->text, err)
                                   : sl_request_param_number(req, name, p->value, err);
    }
    const struct {
        const char *key;
        double v;
    } out[] = {{"duration_s", s->duration_s}, {"sample_rate_hz", s->sample_rate_hz},
               {"rtol", s->rtol}, {"atol", s->atol}, {"max_steps", (double)s->max_steps},
               {"max_wall_s", s->max_wall_s}, {"pace", s->pace},
               {"batch_frames", (double)s->batch_frames}};
    for (size_t i = 0; rc == 0 && i < SL_COUNT(out); i++)
        if (out[i].v != 0) /* NaN too: the builder refuses it */
            rc = sl_request_output_number(req, out[i].key, out[i].v, err);
    for (uint32_t i = 0; rc == 0 && i < s->channels._length; i++)
        rc = sl_request_channel(req, or_empty(s->channels._buffer[i]), err);
    if (rc == 0)
        rc = sl_request_finish(req, limits, err);
    return rc;
}

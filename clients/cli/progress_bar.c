/* progress_bar.c — see progress_bar.h. */
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "progress_bar.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_bar_draw(double fraction, const char *count, double elapsed_s, double eta_s,
                  const char *extra)
{
    enum { WIDTH = 30 };
    if (!(fraction >= 0))
        fraction = 0;
    if (fraction > 1)
        fraction = 1;
    size_t fill = (size_t)(fraction * WIDTH);
    char bar[WIDTH + 1];
    for (size_t i = 0; i < WIDTH; i++)
        bar[i] = i < fill ? '#' : '.';
    bar[WIDTH] = '\0';
    fprintf(stderr, "\r[%s] %s %3.0f %%  %.1f s", bar, count, 100.0 * fraction, elapsed_s);
    if (extra)
        fprintf(stderr, "  %s", extra);
    if (isnan(eta_s))
        fputs("  eta ?\033[K", stderr);
    else
        fprintf(stderr, "  eta %.1f s\033[K", eta_s);
    fflush(stderr);
}

static void draw_run(cli_bar_sink *b, double t)
{
    double elapsed = now_s() - b->start_s;
    double f = b->duration_s > 0 ? t / b->duration_s : 1;
    char count[64];
    snprintf(count, sizeof count, "t %.4g/%.4g s", t, b->duration_s);
    cli_bar_draw(f, count, elapsed, f > 0 ? elapsed * (1 - f) / f : NAN, NULL);
    b->last_draw_s = now_s();
    b->drawn = 1;
}

static int bar_frame(void *ctx, double t, const double *values, size_t n)
{
    cli_bar_sink *b = ctx;
    if (now_s() - b->last_draw_s >= 0.1)
        draw_run(b, t);
    return b->inner.frame ? b->inner.frame(b->inner.ctx, t, values, n) : 0;
}

sl_sink cli_bar_sink_wrap(cli_bar_sink *b, sl_sink inner, double duration_s)
{
    b->inner = inner;
    b->duration_s = duration_s;
    b->start_s = now_s();
    b->last_draw_s = b->start_s; /* the first bar after 0.1 s: a quick run draws none */
    b->drawn = 0;
    return (sl_sink){.frame = bar_frame, .ctx = b};
}

void cli_bar_sink_end(cli_bar_sink *b)
{
    if (!b->drawn)
        return;
    draw_run(b, b->duration_s);
    fputs("\n", stderr);
}

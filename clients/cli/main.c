/* main.c — `steerlab`: dispatch to the sub-commands. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "steerlab/buf.h"

static const char usage[] =
    "usage: steerlab COMMAND [ARGS]\n"
    "  models [--json] [--server URL]       list the models\n"
    "  describe MODEL [--json|--markdown] [--server URL]  parameter, channel and metric tables\n"
    "  run MODEL [--set NAME=VALUE]... [--params FILE.json] [--json] [--series]\n"
    "            [--csv FILE] [--duration S] [--rate HZ] [--channels a,b,...]\n"
    "            [--server URL | --dds [--pace R]]\n"
    "                                       run a model in-process and print its result\n"
    "  sweep SPEC.json [--workers N] [--shard K/N] [--json|--csv|--analyses-csv]\n"
    "            [--progress]                run a sweep spec in-process on N workers\n"
    "  merge SHARD.json... [--json|--csv|--analyses-csv|--table]\n"
    "                                       join shard outputs into the whole sweep\n"
    "--server URL sends the request to a steerlabd (e.g. http://127.0.0.1:8080) and prints\n"
    "its JSON answer; --dds runs it on a steerlabd over DDS topics (loopback config by\n"
    "default), --pace R asks for frames at R times wall-clock rate\n"
    "exit status: 0 success, 2 bad input (message on stderr), 1 model failure\n";

/* Column by column: sub-command name, handler. */
static const struct {
    const char *name;
    int (*run)(int argc, char **argv);
} commands[] = {
    {"models", cli_models},
    {"describe", cli_describe},
    {"run", cli_run},
    {"sweep", cli_sweep},
    {"merge", cli_merge},
};

int cli_fail(const sl_error *err)
{
    fprintf(stderr, "steerlab: %s\n", err->message);
    return sl_error_exit_code(err->code);
}

int cli_usage(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("steerlab: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputs("\n", stderr);
    va_end(ap);
    return 2;
}

char *cli_read_file(const char *path, size_t *len, sl_error *err)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        sl_error_set(err, SL_EPARSE, "", "cannot open %s", path);
        return NULL;
    }
    sl_buf b = {0};
    char chunk[65536];
    size_t n;
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0)
        sl_buf_append(&b, chunk, n);
    fclose(f);
    if (b.failed || b.data == NULL) {
        sl_buf_free(&b);
        sl_error_set(err, SL_EPARSE, "", "%s is empty or unreadable", path);
        return NULL;
    }
    *len = b.len;
    return sl_buf_take(&b);
}

int cli_write_stdout(const char *data, size_t len)
{
    if (len && fwrite(data, 1, len, stdout) != len)
        return 1;
    return fflush(stdout) == 0 ? 0 : 1;
}

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        fputs(usage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0)
            return commands[i].run(argc - 1, argv + 1);
    fputs(usage, stderr);
    return cli_usage("unknown command '%s'", argv[1]);
}

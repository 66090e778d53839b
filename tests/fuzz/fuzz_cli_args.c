/* fuzz_cli_args.c — libFuzzer harness for the CLI's arguments: `steerlab run MODEL …`
 * through cli_run_parse (clients/cli/run_args.c, what cmd_run.c calls) to a finished
 * request, with no run, no network and no file (--params files are refused here).
 *
 * The input is the argument vector, NUL-separated ("run\0pull\0--set\0speed_kph=90"); a
 * first word other than "run" is taken as the model. Checked on every input: no crash,
 * sanitizer report or hang; a rejection's error document is valid UTF-8 JSON text; an
 * accepted request's canonical document parses back (HTTP parser) to the same text. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "run_args.h"
#include "steerlab/json.h"
#include "utf8_check.h"

#define MAXARGS 64

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static sl_request req, again;
    char *text = malloc(size + 1);
    if (text == NULL)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    char *argv[MAXARGS + 2];
    int argc = 0;
    argv[argc++] = "run";
    for (size_t i = 0; i <= size && argc < MAXARGS;) {
        char *w = text + i;
        size_t n = strlen(w);
        if (!(argc == 1 && strcmp(w, "run") == 0))
            argv[argc++] = w;
        i += n + 1;
    }
    argv[argc] = NULL;
    cli_run_args a;
    sl_error err;
    sl_buf b = {0};
    if (cli_run_parse(argc, argv, NULL, &req, &a, &err) != 0) {
        sl_json_error(&b, &err);
        if (!fuzz_valid_utf8(b.data, b.len))
            abort();
        sl_buf_free(&b);
        free(text);
        return 0;
    }
    sl_request_json(&b, &req);
    sl_buf b2 = {0};
    if (sl_request_parse_json(b.data, b.len, NULL, NULL, &again, &err) != 0)
        abort(); /* accepted on the command line, so its document must be accepted */
    sl_request_json(&b2, &again);
    if (b.len != b2.len || memcmp(b.data, b2.data, b.len) != 0)
        abort();
    sl_buf_free(&b);
    sl_buf_free(&b2);
    free(text);
    return 0;
}

/* cmd_merge.c — `steerlab merge SHARD.json... [--json|--csv|--analyses-csv]`: joins the
 * --json outputs of `steerlab sweep --shard K/N` (every K of one N, any order) into the
 * result of the whole design. Its "cases" and "analyses" are exactly those of the unsharded
 * run (tests/cli/sweep.sh checks it). Default output: the result document. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "steerlab/sweep.h"

int cli_merge(int argc, char **argv)
{
    int format = CLI_SWEEP_JSON;
    size_t n = 0;
    char **texts = calloc((size_t)argc, sizeof *texts);
    size_t *lens = calloc((size_t)argc, sizeof *lens);
    sl_error err = {0};
    sl_sweep *sw = NULL;
    int rc = 0;
    if (texts == NULL || lens == NULL) {
        rc = 1;
        goto done;
    }
    for (int i = 1; i < argc; i++) {
        if (cli_sweep_format_option(argv[i], &format))
            continue;
        if (strcmp(argv[i], "--table") == 0) {
            format = CLI_SWEEP_TABLE;
            continue;
        }
        if (argv[i][0] == '-') {
            rc = cli_usage("merge: unknown option '%s'", argv[i]);
            goto done;
        }
        texts[n] = cli_read_file(argv[i], &lens[n], &err);
        if (texts[n] == NULL) {
            rc = cli_fail(&err);
            goto done;
        }
        n++;
    }
    if (n == 0) {
        rc = cli_usage("merge: which shard outputs? (steerlab merge SHARD.json...)");
        goto done;
    }
    if (sl_sweep_merge(&sw, (const char *const *)texts, lens, n, NULL, &err) != 0) {
        rc = cli_fail(&err);
        goto done;
    }
    rc = cli_sweep_output(sw, format);
done:
    sl_sweep_destroy(sw);
    for (size_t i = 0; texts && i < n; i++)
        free(texts[i]);
    free(texts);
    free(lens);
    return rc;
}

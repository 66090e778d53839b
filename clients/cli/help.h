/* help.h — the `steerlab` command's help texts (help.c): the overview and one text per
 * sub-command, printed by `steerlab help [CMD]`, `steerlab CMD --help` and on usage errors. */
#ifndef SL_CLI_HELP_H
#define SL_CLI_HELP_H

#include <stdio.h>

/* Prints the overview (every command, one line each) to f. */
void cli_help_overview(FILE *f);

/* Prints the help of command `name` to f; returns 0, or -1 (nothing printed) when there is no
 * such command. */
int cli_help_command(FILE *f, const char *name);

#endif

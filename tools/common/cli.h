/* tools/common/cli.h - what every zk subcommand shares: the one-line error and
 * exit 2, --model loading, positional number parsing. */
#ifndef ZK_TOOLS_CLI_H
#define ZK_TOOLS_CLI_H

#include <stdio.h>
#include "zednik/zednik.h"

#define ZK_EXIT_BADINPUT 2

typedef struct zk_cli_t {
    const char *cmd;         /* subcommand name, for messages */
    const char *model_path;  /* --model FILE or NULL */
    zk_model_t model;        /* loaded model (nominal by default) */
    int npos;
    char **pos;              /* positional arguments */
} zk_cli_t;

/* Prints "zk CMD: message" on stderr and exits 2. */
void zk_cli_die(const zk_cli_t *c, const char *fmt, ...)
    __attribute__((format(printf, 2, 3), noreturn));

/* Splits argv into options and positionals. flags: NULL-terminated list of
 * boolean options ("--all"); valued: options taking a value ("--config").
 * Unknown options are fatal. Values land in vals[i] for valued[i]. */
void zk_cli_parse(zk_cli_t *c, int argc, char **argv, const char *const *flags,
                  int *flag_set, const char *const *valued, const char **vals);

/* Loads --model (or the nominal model). */
void zk_cli_model(zk_cli_t *c);

/* Parses positionals [from, from + n) as finite numbers named names[i]. */
void zk_cli_numbers(const zk_cli_t *c, int from, int n, double *out,
                    const char *const *names);

/* Prints n numbers separated by spaces and a newline, exactly. */
void zk_cli_print(FILE *f, const double *v, int n);

#endif

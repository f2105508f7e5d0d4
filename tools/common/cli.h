/* tools/common/cli.h - what every zk subcommand shares: the option layer
 * with --model added to each table, the one-line error and exit 2, --model
 * loading, positional number parsing, checked output. */
#ifndef ZK_TOOLS_CLI_H
#define ZK_TOOLS_CLI_H

#include <stdio.h>
#include "zednik/zednik.h"
#include "common/io.h"
#include "common/opt.h"

typedef struct zk_cli_t {
    const char *cmd;         /* subcommand name, for messages */
    char name[48];           /* "zk CMD" */
    const char *model_path;  /* --model FILE or NULL */
    const char *model_help;  /* --model's help text; NULL: the generic one */
    zk_model_t model;        /* loaded model (nominal by default) */
    int npos;
    char **pos;              /* positional arguments */
} zk_cli_t;

/* Prints "zk CMD: message" on stderr and exits 2: zk_opt_die (opt.h) with
 * the subcommand's name. */
void zk_cli_die(const zk_cli_t *c, const char *fmt, ...)
    __attribute__((format(printf, 2, 3), noreturn));

/* Parses argv against opts (terminated by {0}; NULL: none) plus --model,
 * --help and --version. synopsis: the positionals for the usage line;
 * about: the usage's paragraph. Positionals land in c->pos. */
void zk_cli_parse(zk_cli_t *c, int argc, char **argv, const char *synopsis,
                  const char *about, const zk_opt_t *opts);

/* Loads --model (or the nominal model). */
void zk_cli_model(zk_cli_t *c);

/* Loads the model (zk_cli_model) and the JSON request file at path (-:
 * stdin) into req; an unreadable file is fatal (exit 2). Returns the
 * decoder's status, msg naming the field (the request is not validated). */
zk_status zk_cli_request(zk_cli_t *c, const char *path, zk_request_t *req, char *msg, size_t cap);

/* zk optimize's steps before optimizing, shared with zk send: the request
 * at path decoded (zk_cli_request) and, when ws is given, validated and
 * prepared against c->model (zk_optimize_prepare: fields, limits, reach,
 * intervals; req is normalised in place). Returns the status; non-zero
 * leaves the error answer (SPEC 6.2: the status, the message naming the
 * field, null loss) in resp. */
zk_status zk_cli_prepare(zk_cli_t *c, const char *path, zk_request_t *req, zk_workspace_t *ws,
                         zk_response_t *resp);

/* Parses positionals [from, from + n) as finite numbers named names[i]. */
void zk_cli_numbers(const zk_cli_t *c, int from, int n, double *out,
                    const char *const *names);

/* Prints n numbers separated by spaces and a newline, exactly. */
void zk_cli_print(FILE *f, const double *v, int n);

/* The exit status of an answer (SPEC 6.3), one rule for zk optimize and
 * zk send: 0 converged or budget; 1 a valid request without a usable path
 * (infeasible, no_finite_loss); 2 every other error. Non-zero also prints
 * "zk CMD: MESSAGE" (the answer's status_message) on stderr. */
int zk_cli_answer_exit(const zk_cli_t *c, const zk_response_t *r);

/* Prints the answer as zk optimize's JSON (SPEC 6.2) on stdout, error
 * answers included, and returns its exit status (zk_cli_answer_exit). */
int zk_cli_answer(const zk_cli_t *c, const zk_response_t *r);

/* The checked end of a subcommand: stdout flushed or exit 2 naming it. */
void zk_cli_done(zk_cli_t *c);

#endif

/* tools/common/opt.h - the one option layer of every program (zk and its
 * subcommands, zkd, zk-bench): a table of named options per program, one
 * strict number parser, `--opt value` and `--opt=value`, --help (usage
 * generated from the table, on stdout, exit 0) and --version everywhere.
 * Every bad option is one line on stderr naming it and exit 2. Also the
 * tools' exit statuses and their one "die" (tools/README.md, "Errors"). */
#ifndef ZK_TOOLS_OPT_H
#define ZK_TOOLS_OPT_H

#include <stdarg.h>
#include <stdio.h>

/* The exit statuses of every program (docs/reference.md 6.3 and the
 * commands' sections); only the command level exits. */
#define ZK_EXIT_OK 0       /* done (zk optimize, zk wall: converged or budget) */
#define ZK_EXIT_NORESULT 1 /* ran, no usable result: a request without a feasible path; zkd: LCM failed */
#define ZK_EXIT_BADINPUT 2 /* bad input or option, a failed write: one line on stderr */
#define ZK_EXIT_NOANSWER 3 /* zk send, zk status: nothing came in time */
#define ZK_EXIT_SIGNOFF 4  /* zk calibrate: not to be signed off; zk status --model: another model */

typedef enum zk_opt_kind {
    ZK_OPT_END = 0, /* terminates a table */
    ZK_OPT_FLAG,    /* int *: set to 1 */
    ZK_OPT_INT,     /* int *: a whole integer in [lo, hi] */
    ZK_OPT_I64,     /* long long *: a whole integer in [lo, hi] (lo == hi: any) */
    ZK_OPT_DOUBLE,  /* double *: a finite number in [lo, hi] (lo == hi: any) */
    ZK_OPT_STRING,  /* const char **: the value as given */
    ZK_OPT_LIST     /* double *: nmin .. nmax finite numbers in [lo, hi], comma-separated */
} zk_opt_kind;

typedef struct zk_opt_t {
    const char *name;   /* "--max-feval" */
    zk_opt_kind kind;
    void *field;        /* where the value lands (see zk_opt_kind) */
    const char *arg;    /* the value's name in the usage ("N", "FILE") */
    const char *help;   /* one line; the usage wraps nothing */
    double lo, hi;      /* range of numbers (lo == hi: unbounded; not for INT) */
    int nmin, nmax;     /* LIST: how many numbers */
    int *count;         /* LIST: how many were given (may be NULL) */
    int *seen;          /* set to 1 when the option is given (may be NULL) */
    const char *alias;  /* an old name accepted too ("--lcm"), not in the usage */
} zk_opt_t;

/* Table rows; trailing designated extras (.seen = &x, .alias = "--old",
 * .count = &n) go in the "...". */
#define ZK_O_FLAG(n, f, h, ...) \
    {.name = (n), .kind = ZK_OPT_FLAG, .field = (f), .help = (h), __VA_ARGS__}
#define ZK_O_STR(n, f, a, h, ...) \
    {.name = (n), .kind = ZK_OPT_STRING, .field = (f), .arg = (a), .help = (h), __VA_ARGS__}
#define ZK_O_INT(n, f, a, h, l, u, ...) \
    {.name = (n), .kind = ZK_OPT_INT, .field = (f), .arg = (a), .help = (h), .lo = (l), .hi = (u), __VA_ARGS__}
#define ZK_O_I64(n, f, a, h, l, u, ...) \
    {.name = (n), .kind = ZK_OPT_I64, .field = (f), .arg = (a), .help = (h), .lo = (l), .hi = (u), __VA_ARGS__}
#define ZK_O_DBL(n, f, a, h, l, u, ...) \
    {.name = (n), .kind = ZK_OPT_DOUBLE, .field = (f), .arg = (a), .help = (h), .lo = (l), .hi = (u), __VA_ARGS__}
#define ZK_O_LIST(n, f, a, h, l, u, mn, mx, ...) \
    {.name = (n), .kind = ZK_OPT_LIST, .field = (f), .arg = (a), .help = (h), .lo = (l), .hi = (u), \
     .nmin = (mn), .nmax = (mx), __VA_ARGS__}
#define ZK_O_END {.kind = ZK_OPT_END}

typedef struct zk_prog_t {
    const char *name;      /* "zk wall", "zkd": prefixes every message */
    const char *synopsis;  /* after the name in the usage line ("REQUEST.json") */
    const char *about;     /* paragraph after the usage line (may be NULL) */
    const zk_opt_t *opts;  /* the program's table */
    const zk_opt_t *more;  /* options shared by a family (zk's --model; may be NULL) */
} zk_prog_t;

/* Parses argv[0 .. argc) (no program name) against p's tables. Positionals
 * (anything not starting with "--": "-" for standard input and negative
 * numbers like -0.5 included; everything after "--") land in pos[] in order
 * (pos must hold argc entries), their count in *npos. --help and --version
 * print and exit 0; a bad option exits 2. */
void zk_opt_parse(const zk_prog_t *p, int argc, char **argv, char **pos, int *npos);

/* The usage text of p (what --help prints). */
void zk_opt_usage(FILE *f, const zk_prog_t *p);

/* The tools' one die: "NAME: message" and a newline on stderr, exit 2
 * (ZK_EXIT_BADINPUT). NAME is the program as its user typed it: "zk wall",
 * "zkd", "zk-bench". zk_cli_die (cli.h) is zk's subcommands' front. */
void zk_opt_die(const char *name, const char *fmt, ...)
    __attribute__((format(printf, 2, 3), noreturn));
void zk_opt_vdie(const char *name, const char *fmt, va_list ap)
    __attribute__((format(printf, 2, 0), noreturn));

/* Strict whole-string integer (base 10, no trailing garbage, within
 * [lo, hi]). Returns 0 on success. */
int zk_opt_parse_ll(const char *s, long long lo, long long hi, long long *out);

#endif

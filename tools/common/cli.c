/* tools/common/cli.c - shared command-line plumbing of zk (see cli.h). */
#include "common/cli.h"
#include "common/fmt.h"
#include "common/model_io.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void zk_cli_die(const zk_cli_t *c, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "zk %s: ", c && c->cmd ? c->cmd : "");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(ZK_EXIT_BADINPUT);
}

void zk_cli_parse(zk_cli_t *c, int argc, char **argv, const char *const *flags,
                  int *flag_set, const char *const *valued, const char **vals)
{
    c->model_path = NULL;
    c->npos = 0;
    c->pos = calloc((size_t)argc + 1, sizeof *c->pos);
    if (!c->pos) zk_cli_die(c, "out of memory");
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strncmp(a, "--", 2) != 0 || a[2] == '\0') {
            c->pos[c->npos++] = argv[i];
            continue;
        }
        if (strcmp(a, "--model") == 0) {
            if (i + 1 >= argc) zk_cli_die(c, "--model needs a FILE");
            c->model_path = argv[++i];
            continue;
        }
        int hit = 0;
        for (int k = 0; flags && flags[k]; k++)
            if (strcmp(a, flags[k]) == 0) { flag_set[k] = 1; hit = 1; }
        for (int k = 0; !hit && valued && valued[k]; k++)
            if (strcmp(a, valued[k]) == 0) {
                if (i + 1 >= argc) zk_cli_die(c, "%s needs a value", a);
                vals[k] = argv[++i];
                hit = 1;
            }
        if (!hit) zk_cli_die(c, "unknown option '%s' (see zk --help)", a);
    }
}

void zk_cli_model(zk_cli_t *c)
{
    if (!c->model_path) {
        zk_model_nominal(&c->model);
        return;
    }
    char msg[512];
    if (zk_tool_model_load(c->model_path, &c->model, msg, sizeof msg) != ZK_OK)
        zk_cli_die(c, "model %s", msg);
}

void zk_cli_numbers(const zk_cli_t *c, int from, int n, double *out,
                    const char *const *names)
{
    for (int i = 0; i < n; i++)
        if (zk_parse_double(c->pos[from + i], &out[i]) != 0)
            zk_cli_die(c, "%s: '%s' is not a finite number", names[i], c->pos[from + i]);
}

void zk_cli_print(FILE *f, const double *v, int n)
{
    char b[32];
    for (int i = 0; i < n; i++) {
        zk_fmt_double(b, sizeof b, v[i]);
        fprintf(f, i ? " %s" : "%s", b);
    }
    fputc('\n', f);
}

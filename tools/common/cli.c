/* tools/common/cli.c - shared command-line plumbing of zk (see cli.h). */
#include "common/cli.h"
#include "common/fmt.h"
#include "common/json_io.h"
#include "common/model_io.h"

#include <stdarg.h>
#include <stdlib.h>

void zk_cli_die(const zk_cli_t *c, const char *fmt, ...)
{
    char name[48]; /* c->name may not be set yet: before zk_cli_parse */
    snprintf(name, sizeof name, "zk %s", c && c->cmd ? c->cmd : "");
    va_list ap;
    va_start(ap, fmt);
    zk_opt_vdie(name, fmt, ap);
}

void zk_cli_parse(zk_cli_t *c, int argc, char **argv, const char *synopsis,
                  const char *about, const zk_opt_t *opts)
{
    snprintf(c->name, sizeof c->name, "zk %s", c->cmd);
    c->model_path = NULL;
    c->npos = 0;
    c->pos = calloc((size_t)argc + 1, sizeof *c->pos);
    if (!c->pos) zk_cli_die(c, "out of memory");
    const zk_opt_t more[] = {
        ZK_O_STR("--model", &c->model_path, "FILE",
                 c->model_help ? c->model_help
                               : "the model file (SPEC 1.3; - for stdin); default: the nominal model"),
        ZK_O_END};
    static const zk_opt_t none[] = {ZK_O_END};
    zk_prog_t p = {c->name, synopsis, about, opts ? opts : none, more};
    zk_opt_parse(&p, argc, argv, c->pos, &c->npos);
}

zk_status zk_cli_request(zk_cli_t *c, const char *path, zk_request_t *req, char *msg, size_t cap)
{
    size_t len;
    zk_cli_model(c);
    char *text = zk_read_file(path, &len, msg, cap);
    if (!text) zk_cli_die(c, "%s", msg);
    zk_status st = zk_json_read_request(text, len, &c->model, req, msg, cap);
    free(text);
    return st;
}

zk_status zk_cli_prepare(zk_cli_t *c, const char *path, zk_request_t *req, zk_workspace_t *ws,
                         zk_response_t *resp)
{
    char msg[512] = "";
    zk_status st = zk_cli_request(c, path, req, msg, sizeof msg);
    if (st) {
        zk_response_error(resp, st, msg);
        return st;
    }
    return ws ? zk_optimize_prepare(&c->model, req, ws, resp) : ZK_OK;
}

void zk_cli_model(zk_cli_t *c)
{
    if (!c->model_path) {
        zk_model_nominal(&c->model);
        return;
    }
    char msg[512], warn[1024];
    if (zk_tool_model_load_warn(c->model_path, &c->model, msg, sizeof msg, warn, sizeof warn))
        zk_cli_die(c, "%s", msg);
    if (warn[0]) fprintf(stderr, "%s: warning: %s\n", c->name, warn);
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

int zk_cli_answer_exit(const zk_cli_t *c, const zk_response_t *r)
{
    int st = r->status;
    if (st == ZK_RESULT_CONVERGED || st == ZK_RESULT_BUDGET) return ZK_EXIT_OK;
    fprintf(stderr, "zk %s: %s\n", c && c->cmd ? c->cmd : "", r->message);
    return st == ZK_EINFEASIBLE || st == ZK_ENOFINITE ? ZK_EXIT_NORESULT : ZK_EXIT_BADINPUT;
}

int zk_cli_answer(const zk_cli_t *c, const zk_response_t *r)
{
    char *json = zk_json_response(r);
    if (!json) zk_cli_die(c, "cannot encode the response");
    puts(json);
    free(json);
    return zk_cli_answer_exit(c, r);
}

void zk_cli_done(zk_cli_t *c)
{
    zk_close_or_die(c->name, stdout, "stdout");
    free(c->pos);
    c->pos = NULL;
}

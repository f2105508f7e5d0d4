/* tools/common/opt.c - the option layer of every program
 * (see opt.h). */
#include "common/opt.h"
#include "common/fmt.h"
#include "common/io.h"
#include "zednik/zednik.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void zk_opt_vdie(const char *name, const char *fmt, va_list ap)
{
    fprintf(stderr, "%s: ", name);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    exit(ZK_EXIT_BADINPUT);
}

void zk_opt_die(const char *name, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    zk_opt_vdie(name, fmt, ap);
}

int zk_opt_parse_ll(const char *s, long long lo, long long hi, long long *out)
{
    char *end;
    if (!s || !*s || isspace((unsigned char)*s)) return -1; /* strtoll would skip it */
    errno = 0;
    long long v = strtoll(s, &end, 10);
    if (errno || *end || end == s || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

static const char *zk__kind_arg(const zk_opt_t *o)
{
    if (o->arg) return o->arg;
    switch (o->kind) {
    case ZK_OPT_INT: case ZK_OPT_I64: return "N";
    case ZK_OPT_DOUBLE: return "X";
    case ZK_OPT_LIST: return "X,..";
    default: return "VALUE";
    }
}

/* One option per row: the name and value at 2, the help at column 29,
 * wrapped at words to 79 columns. */
static void zk__usage_opts(FILE *f, const zk_opt_t *t)
{
    enum { COL = 29, WIDTH = 79 };
    for (; t && t->kind != ZK_OPT_END; t++) {
        char left[64];
        if (t->kind == ZK_OPT_FLAG)
            snprintf(left, sizeof left, "%s", t->name);
        else
            snprintf(left, sizeof left, "%s %s", t->name, zk__kind_arg(t));
        int col = fprintf(f, "  %s", left);
        if (col >= COL - 1) { fputc('\n', f); col = 0; }
        /* the range comes from the table too, so the text cannot disagree */
        char help[512];
        if ((t->kind == ZK_OPT_INT || t->kind == ZK_OPT_I64 || t->kind == ZK_OPT_DOUBLE) && t->lo != t->hi)
            snprintf(help, sizeof help, "%s (%.15g..%.15g)", t->help, t->lo, t->hi);
        else if (t->kind == ZK_OPT_LIST && t->lo != t->hi)
            snprintf(help, sizeof help, "%s (each %.15g..%.15g)", t->help, t->lo, t->hi);
        else
            snprintf(help, sizeof help, "%s", t->help);
        const char *h = help;
        while (*h) {
            size_t w = strcspn(h, " ");
            int first = col < COL;
            if (!first && col + 1 + (int)w > WIDTH) { fputc('\n', f); col = 0; first = 1; }
            if (first) col += fprintf(f, "%*s", COL - col, "");
            else col += fprintf(f, " ");
            col += fprintf(f, "%.*s", (int)w, h);
            h += w;
            while (*h == ' ') h++;
        }
        fputc('\n', f);
    }
}

void zk_opt_usage(FILE *f, const zk_prog_t *p)
{
    fprintf(f, "usage: %s%s%s [options]\n", p->name, p->synopsis ? " " : "",
            p->synopsis ? p->synopsis : "");
    if (p->about) fprintf(f, "\n%s", p->about);
    fprintf(f, "\noptions:\n");
    zk__usage_opts(f, p->opts);
    zk__usage_opts(f, p->more);
    zk__usage_opts(f, (const zk_opt_t[]){
        ZK_O_FLAG("--help", NULL, "this text, on stdout"),
        ZK_O_FLAG("--version", NULL, "the version (" ZK_VERSION ")"), ZK_O_END});
}

static const zk_opt_t *zk__find(const zk_opt_t *t, const char *name, size_t len)
{
    for (; t && t->kind != ZK_OPT_END; t++)
        if ((strlen(t->name) == len && strncmp(t->name, name, len) == 0) ||
            (t->alias && strlen(t->alias) == len && strncmp(t->alias, name, len) == 0))
            return t;
    return NULL;
}

static void zk__number(const zk_prog_t *p, const zk_opt_t *o, const char *v)
{
    if (o->kind == ZK_OPT_INT || o->kind == ZK_OPT_I64) {
        long long lo = o->kind == ZK_OPT_INT ? INT_MIN : LLONG_MIN;
        long long hi = o->kind == ZK_OPT_INT ? INT_MAX : LLONG_MAX;
        if (o->lo != o->hi) { lo = (long long)o->lo; hi = (long long)o->hi; }
        long long x;
        if (zk_opt_parse_ll(v, lo, hi, &x)) {
            if (o->lo != o->hi)
                zk_opt_die(p->name, "%s: '%s' is not an integer in [%lld, %lld]", o->name, v, lo, hi);
            zk_opt_die(p->name, "%s: '%s' is not an integer", o->name, v);
        }
        if (o->kind == ZK_OPT_INT) *(int *)o->field = (int)x;
        else *(long long *)o->field = x;
        return;
    }
    double x;
    if (isspace((unsigned char)*v) || zk_parse_double(v, &x) || (o->lo != o->hi && !(x >= o->lo && x <= o->hi))) {
        if (o->lo != o->hi)
            zk_opt_die(p->name, "%s: '%s' is not a number in [%g, %g]", o->name, v, o->lo, o->hi);
        zk_opt_die(p->name, "%s: '%s' is not a finite number", o->name, v);
    }
    *(double *)o->field = x;
}

static void zk__list(const zk_prog_t *p, const zk_opt_t *o, const char *v)
{
    double *out = o->field;
    int n = 0;
    const char *s = v;
    char want[64];
    if (o->nmin == o->nmax) snprintf(want, sizeof want, "%d", o->nmin);
    else snprintf(want, sizeof want, "%d .. %d", o->nmin, o->nmax);
    for (;;) {
        const char *e = strchr(s, ',');
        size_t len = e ? (size_t)(e - s) : strlen(s);
        char tok[64];
        double x;
        if (n >= o->nmax || len >= sizeof tok) n = -1;
        if (n >= 0) {
            memcpy(tok, s, len);
            tok[len] = '\0';
            if (isspace((unsigned char)*tok) || zk_parse_double(tok, &x) || (o->lo != o->hi && !(x >= o->lo && x <= o->hi))) n = -1;
        }
        if (n < 0) break;
        out[n++] = x;
        if (!e) break;
        s = e + 1;
    }
    if (n < o->nmin) {
        if (o->lo != o->hi)
            zk_opt_die(p->name, "%s: '%s': want %s numbers in [%g, %g] separated by commas", o->name,
                       v, want, o->lo, o->hi);
        zk_opt_die(p->name, "%s: '%s': want %s numbers separated by commas", o->name, v, want);
    }
    if (o->count) *o->count = n;
}

void zk_opt_parse(const zk_prog_t *p, int argc, char **argv, char **pos, int *npos)
{
    *npos = 0;
    int only_pos = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        int is_opt = !only_pos && a[0] == '-' && a[1] != '\0' &&
                     !(a[1] >= '0' && a[1] <= '9') && a[1] != '.';
        if (!is_opt) {
            pos[(*npos)++] = argv[i];
            continue;
        }
        if (strcmp(a, "--") == 0) { only_pos = 1; continue; }
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            zk_opt_usage(stdout, p);
            zk_close_or_die(p->name, stdout, "stdout");
            exit(0);
        }
        if (strcmp(a, "--version") == 0) {
            printf("%s %s\n", p->name, ZK_VERSION);
            zk_close_or_die(p->name, stdout, "stdout");
            exit(0);
        }
        const char *eq = a[1] == '-' ? strchr(a, '=') : NULL;
        size_t len = eq ? (size_t)(eq - a) : strlen(a);
        const zk_opt_t *o = a[1] == '-' ? zk__find(p->opts, a, len) : NULL;
        if (!o && a[1] == '-') o = zk__find(p->more, a, len);
        if (!o) zk_opt_die(p->name, "unknown option %.*s (see %s --help)", (int)len, a, p->name);
        if (o->seen) *o->seen = 1;
        if (o->kind == ZK_OPT_FLAG) {
            if (eq) zk_opt_die(p->name, "%s takes no value", o->name);
            *(int *)o->field = 1;
            continue;
        }
        const char *v = eq ? eq + 1 : NULL;
        if (!v) {
            if (i + 1 >= argc) zk_opt_die(p->name, "%s needs a value (%s)", o->name, zk__kind_arg(o));
            v = argv[++i];
        }
        switch (o->kind) {
        case ZK_OPT_STRING: *(const char **)o->field = v; break;
        case ZK_OPT_LIST: zk__list(p, o, v); break;
        default: zk__number(p, o, v); break;
        }
    }
}

/* tools/lcm/gen/lcm_wire_gen.c - the LCM wire layout of every struct in
 * the .lcm files given, as a C header of macros (stdout) that
 * tools/lcm/lcm_wire.c walks before lcm-gen's decoder sees a packet. Run
 * by the Makefile on lcmtypes/ into build/lcmgen/c/lcm_wire_layout.h (never
 * committed), so the prechecks follow the schema: a new field moves the
 * offsets and sizes here, not in hand-kept byte counts.
 *
 * Per struct P_S (package P, struct S), after the 8-byte fingerprint:
 *   ZK_WIRE_P_S_STEPS   the layout as {kind, count, bytes} steps
 *                       (lcm_wire.h's zk_wire_kind): FIXED bytes, COUNT
 *                       (an integer that sizes a later array, recorded),
 *                       STRING, ARRAY (count x bytes), STRINGS (count);
 *   ZK_WIRE_P_S_NSTEPS, ZK_WIRE_P_S_PREFIX (the bytes before the first
 *                       variable-size field: every packet has them);
 *   ZK_WIRE_P_S_OFF_f   the offset of each field f inside the prefix;
 *   ZK_WIRE_P_S_COUNT_f the count index of each count field f;
 *   ZK_WIRE_P_S_PER_f, ZK_WIRE_P_S_STRS_f: the bytes and the strings per
 *                       unit of count f; ZK_WIRE_P_S_FIXED (every byte but
 *                       the strings' characters and the arrays),
 *                       ZK_WIRE_P_S_NSTRINGS (single strings),
 *                       ZK_WIRE_P_S_NCOUNTS.
 * What LCM allows and this does not need (an array with two variable
 * dimensions, a variable array of strings' arrays or of structs holding
 * strings or arrays, counts inside nested structs) is refused naming the
 * file and line. */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXS 64    /* structs */
#define MAXM 128   /* members per struct */
#define MAXD 4     /* dimensions per member */
#define MAXSTEP 512
#define NAME 96

typedef struct {
    char type[NAME], name[NAME];
    int ndim, line;
    char dim[MAXD][NAME]; /* a number, a constant or a field */
} member_t;

typedef struct {
    char pkg[NAME], name[NAME], file[256];
    int nm, nconst;
    member_t m[MAXM];
    char cname[MAXM][NAME];
    long cval[MAXM];
} struct_t;

static struct_t S[MAXS];
static int NS;

enum { FIXED, COUNT, STRING, ARRAY, STRINGS };
static const char *const KIND[] = {"ZK_WIRE_FIXED", "ZK_WIRE_COUNT", "ZK_WIRE_STRING", "ZK_WIRE_ARRAY",
                                   "ZK_WIRE_STRINGS"};
typedef struct {
    int kind, count;
    long bytes;
} step_t;

/* ---- reading the schema ---- */

typedef struct {
    const char *file, *p;
    int line;
    char tok[NAME];
} lex_t;

static void die(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "lcm_wire_gen: %s:%d: ", file, line);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    exit(1);
}

static void skip_space(lex_t *x)
{
    for (;;) {
        while (isspace((unsigned char)*x->p)) x->line += *x->p++ == '\n';
        if (x->p[0] == '/' && x->p[1] == '/') {
            while (*x->p && *x->p != '\n') x->p++;
        } else if (x->p[0] == '/' && x->p[1] == '*') {
            const char *e = strstr(x->p + 2, "*/");
            if (!e) die(x->file, x->line, "unterminated comment");
            for (; x->p < e + 2; x->p++) x->line += *x->p == '\n';
        } else {
            return;
        }
    }
}

/* the next token: a name (dots allowed), a number or one punctuation
 * character; "" at the end */
static const char *next(lex_t *x)
{
    skip_space(x);
    size_t n = 0;
    if (isalnum((unsigned char)*x->p) || *x->p == '_' || *x->p == '-') {
        while (isalnum((unsigned char)x->p[n]) || x->p[n] == '_' || x->p[n] == '.' || (n == 0 && x->p[n] == '-'))
            n++;
    } else if (*x->p) {
        n = 1;
    }
    if (n >= NAME) die(x->file, x->line, "name too long");
    memcpy(x->tok, x->p, n);
    x->tok[n] = '\0';
    x->p += n;
    return x->tok;
}

static void expect(lex_t *x, const char *want)
{
    if (strcmp(next(x), want) != 0) die(x->file, x->line, "expected '%s', got '%s'", want, x->tok);
}

static void read_const(lex_t *x, struct_t *s)
{
    next(x); /* the type */
    do {
        if (s->nconst == MAXM) die(x->file, x->line, "too many constants");
        snprintf(s->cname[s->nconst], NAME, "%s", next(x));
        expect(x, "=");
        s->cval[s->nconst++] = strtol(next(x), NULL, 0);
    } while (strcmp(next(x), ",") == 0);
    if (strcmp(x->tok, ";") != 0) die(x->file, x->line, "expected ';' after a constant");
}

/* "type name[d]...[, name[d]...];" */
static void read_members(lex_t *x, struct_t *s, const char *type)
{
    do {
        if (s->nm == MAXM) die(x->file, x->line, "too many members");
        member_t *m = &s->m[s->nm++];
        snprintf(m->type, NAME, "%s", type);
        snprintf(m->name, NAME, "%s", next(x));
        m->line = x->line;
        m->ndim = 0;
        while (strcmp(next(x), "[") == 0) {
            if (m->ndim == MAXD) die(x->file, x->line, "%s: too many dimensions", m->name);
            snprintf(m->dim[m->ndim++], NAME, "%s", next(x));
            expect(x, "]");
        }
    } while (strcmp(x->tok, ",") == 0);
    if (strcmp(x->tok, ";") != 0) die(x->file, x->line, "expected ';', got '%s'", x->tok);
}

static void read_struct(lex_t *x, const char *pkg)
{
    if (NS == MAXS) die(x->file, x->line, "too many structs");
    struct_t *s = &S[NS++];
    snprintf(s->pkg, NAME, "%s", pkg);
    snprintf(s->name, NAME, "%s", next(x));
    snprintf(s->file, sizeof s->file, "%s", x->file);
    expect(x, "{");
    for (;;) {
        char type[NAME];
        snprintf(type, NAME, "%s", next(x));
        if (strcmp(type, "}") == 0) break;
        if (!type[0]) die(x->file, x->line, "struct %s: no closing brace", s->name);
        if (strcmp(type, "const") == 0) read_const(x, s);
        else read_members(x, s, type);
    }
}

static void read_file(const char *file)
{
    FILE *f = fopen(file, "rb");
    if (!f) die(file, 0, "cannot open");
    static char text[1 << 20];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    if (n == sizeof text - 1) die(file, 0, "larger than 1 MiB");
    text[n] = '\0';
    lex_t x = {file, text, 1, ""};
    char pkg[NAME] = "";
    for (next(&x); x.tok[0]; next(&x)) {
        if (strcmp(x.tok, "package") == 0) {
            snprintf(pkg, NAME, "%s", next(&x));
            expect(&x, ";");
        } else if (strcmp(x.tok, "struct") == 0) {
            read_struct(&x, pkg);
        } else if (strcmp(x.tok, ";") != 0) {
            die(file, x.line, "'%s': only package, struct and const are understood", x.tok);
        }
    }
}

/* ---- the layout ---- */

static long primitive_size(const char *t)
{
    static const struct { const char *name; long size; } P[] = {
        {"int8_t", 1}, {"boolean", 1}, {"byte", 1}, {"int16_t", 2}, {"int32_t", 4},
        {"float", 4}, {"int64_t", 8}, {"double", 8}};
    for (size_t i = 0; i < sizeof P / sizeof P[0]; i++)
        if (strcmp(t, P[i].name) == 0) return P[i].size;
    return 0;
}

static const struct_t *find_struct(const char *type, const char *pkg)
{
    const char *dot = strrchr(type, '.');
    size_t np = dot ? (size_t)(dot - type) : strlen(pkg);
    const char *p = dot ? type : pkg, *name = dot ? dot + 1 : type;
    for (int i = 0; i < NS; i++)
        if (strcmp(name, S[i].name) == 0 && strlen(S[i].pkg) == np && strncmp(p, S[i].pkg, np) == 0) return &S[i];
    return NULL;
}

static int member_index(const struct_t *s, const char *name)
{
    for (int i = 0; i < s->nm; i++)
        if (strcmp(s->m[i].name, name) == 0) return i;
    return -1;
}

/* a dimension's value, or -1 when a field gives it */
static long dim_value(const struct_t *s, const member_t *m, const char *d)
{
    if (isdigit((unsigned char)d[0])) return strtol(d, NULL, 10);
    for (int i = 0; i < s->nconst; i++)
        if (strcmp(s->cname[i], d) == 0) return s->cval[i];
    int k = member_index(s, d);
    if (k < 0 || k >= (int)(m - s->m)) die(s->file, m->line, "%s: dimension '%s' is not an earlier field", m->name, d);
    if (s->m[k].ndim || !primitive_size(s->m[k].type) || strstr("float double boolean", s->m[k].type))
        die(s->file, m->line, "%s: dimension '%s' is not an integer field", m->name, d);
    return -1;
}

typedef struct {
    step_t st[MAXSTEP];
    int n;
    const struct_t *top;
    int counts[MAXM]; /* top's member index of each count */
    int ncounts;
} layout_t;

static void add(layout_t *L, int kind, int count, long bytes, const char *file, int line)
{
    step_t *last = L->n ? &L->st[L->n - 1] : NULL;
    /* adjacent fixed runs, and arrays sized by one count, are one step */
    if (last && kind == FIXED && last->kind == FIXED) { last->bytes += bytes; return; }
    if (last && kind == ARRAY && last->kind == ARRAY && last->count == count) { last->bytes += bytes; return; }
    if (L->n == MAXSTEP) die(file, line, "more than %d steps", MAXSTEP);
    L->st[L->n++] = (step_t){kind, count, bytes};
}

static int count_of(layout_t *L, int member)
{
    for (int i = 0; i < L->ncounts; i++)
        if (L->counts[i] == member) return i;
    L->counts[L->ncounts] = member;
    return L->ncounts++;
}

static int is_count(const struct_t *s, int k)
{
    for (int i = k + 1; i < s->nm; i++)
        for (int d = 0; d < s->m[i].ndim; d++)
            if (strcmp(s->m[i].dim[d], s->m[k].name) == 0) return 1;
    return 0;
}

static long flatten(layout_t *L, const struct_t *s, int nested);

/* the bytes of one element of m's type when fixed, else -1 (a string, or
 * a struct holding one) */
static long element_size(const struct_t *s, const member_t *m)
{
    long w = primitive_size(m->type);
    if (w || strcmp(m->type, "string") == 0) return w ? w : -1;
    const struct_t *t = find_struct(m->type, s->pkg);
    if (!t) die(s->file, m->line, "%s: unknown type '%s'", m->name, m->type);
    layout_t tmp = {.top = t};
    return flatten(&tmp, t, 1);
}

/* one element of m's type appended */
static void add_element(layout_t *L, const struct_t *s, const member_t *m)
{
    long w = primitive_size(m->type);
    if (w) add(L, FIXED, 0, w, s->file, m->line);
    else if (strcmp(m->type, "string") == 0) add(L, STRING, 0, 0, s->file, m->line);
    else flatten(L, find_struct(m->type, s->pkg), 1);
}

static void add_member(layout_t *L, const struct_t *s, int k, int nested)
{
    const member_t *m = &s->m[k];
    long fixed = 1;
    int var = -1;
    for (int d = 0; d < m->ndim; d++) {
        long v = dim_value(s, m, m->dim[d]);
        if (v >= 0) { fixed *= v; continue; }
        if (nested) die(s->file, m->line, "%s: a variable dimension inside a nested struct", m->name);
        if (var >= 0) die(s->file, m->line, "%s: two variable dimensions", m->name);
        var = member_index(s, m->dim[d]);
    }
    if (!nested && is_count(s, k)) {
        add(L, COUNT, count_of(L, k), primitive_size(m->type), s->file, m->line);
        return;
    }
    if (var < 0) {
        for (long i = 0; i < fixed; i++) add_element(L, s, m);
        return;
    }
    long w = element_size(s, m);
    if (w >= 0) add(L, ARRAY, count_of(L, var), fixed * w, s->file, m->line);
    else if (strcmp(m->type, "string") == 0 && fixed == 1) add(L, STRINGS, count_of(L, var), 0, s->file, m->line);
    else die(s->file, m->line, "%s: a variable array of variable-size elements", m->name);
}

/* s's fields appended; returns their bytes when all are fixed, else -1 */
static long flatten(layout_t *L, const struct_t *s, int nested)
{
    int first = L->n;
    for (int k = 0; k < s->nm; k++) add_member(L, s, k, nested);
    long bytes = 0;
    for (int i = first; i < L->n; i++) {
        if (L->st[i].kind != FIXED) return -1;
        bytes += L->st[i].bytes;
    }
    return bytes;
}

/* ---- the header ---- */

static void emit_offsets(const layout_t *L, const char *id)
{
    const struct_t *s = L->top;
    long pos = 8; /* the fingerprint */
    for (int k = 0; k < s->nm; k++) {
        printf("#define ZK_WIRE_%s_OFF_%s %ld\n", id, s->m[k].name, pos);
        layout_t one = {.top = s};
        memcpy(one.counts, L->counts, sizeof one.counts);
        one.ncounts = L->ncounts;
        add_member(&one, s, k, 0);
        if (one.n != 1 || (one.st[0].kind != FIXED && one.st[0].kind != COUNT)) break;
        pos += one.st[0].bytes;
    }
    printf("#define ZK_WIRE_%s_PREFIX %ld\n", id, pos);
}

static void emit_totals(const layout_t *L, const char *id)
{
    long fixed = 8, nstrings = 0;
    for (int i = 0; i < L->n; i++) {
        if (L->st[i].kind == FIXED || L->st[i].kind == COUNT) fixed += L->st[i].bytes;
        if (L->st[i].kind == STRING) fixed += 4, nstrings++;
    }
    printf("#define ZK_WIRE_%s_FIXED %ld\n#define ZK_WIRE_%s_NSTRINGS %ld\n", id, fixed, id, nstrings);
    printf("#define ZK_WIRE_%s_NCOUNTS %d\n", id, L->ncounts);
    for (int c = 0; c < L->ncounts; c++) {
        long per = 0, strs = 0;
        for (int i = 0; i < L->n; i++) {
            if (L->st[i].count != c) continue;
            if (L->st[i].kind == ARRAY) per += L->st[i].bytes;
            if (L->st[i].kind == STRINGS) strs++;
        }
        const char *f = L->top->m[L->counts[c]].name;
        printf("#define ZK_WIRE_%s_COUNT_%s %d\n#define ZK_WIRE_%s_PER_%s %ld\n#define ZK_WIRE_%s_STRS_%s %ld\n",
               id, f, c, id, f, per, id, f, strs);
    }
}

static void emit(const struct_t *s)
{
    layout_t L = {.top = s};
    flatten(&L, s, 0);
    char id[2 * NAME + 1];
    snprintf(id, sizeof id, "%s%s%s", s->pkg, s->pkg[0] ? "_" : "", s->name);
    printf("\n/* %s.%s (%s) */\n#define ZK_WIRE_%s_STEPS", s->pkg, s->name, s->file, id);
    for (int i = 0; i < L.n; i++)
        printf("%s \\\n    {%s, %d, %ld}", i ? "," : "", KIND[L.st[i].kind], L.st[i].count, L.st[i].bytes);
    printf("\n#define ZK_WIRE_%s_NSTEPS %d\n", id, L.n);
    emit_offsets(&L, id);
    emit_totals(&L, id);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: lcm_wire_gen FILE.lcm... > lcm_wire_layout.h\n");
        return 2;
    }
    for (int i = 1; i < argc; i++) read_file(argv[i]);
    printf("/* generated by tools/lcm/gen/lcm_wire_gen.c from the .lcm files: do not edit.\n"
           " * The wire layout after each fingerprint; tools/lcm/lcm_wire.h defines the\n"
           " * step kinds. */\n#ifndef ZK_LCM_WIRE_LAYOUT_H\n#define ZK_LCM_WIRE_LAYOUT_H\n");
    for (int i = 0; i < NS; i++) emit(&S[i]);
    printf("\n#endif\n");
    return ferror(stdout) || fflush(stdout) ? 1 : 0;
}

/* tools/common/json_util.c - see json_util.h: the readers and the one place
 * each fault's wording is written. */
#include "common/json_util.h"
#include "common/fmt.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int zk_jmissing(char *msg, size_t cap, const char *path, const char *want)
{
    if (msg && cap) snprintf(msg, cap, "%s: missing (want %s)", path, want);
    return -ZK_JF_MISSING;
}

/* BUF (an array) from the caller's format and its variadic arguments */
#define ZK__VTEXT(buf, fmt)                          \
    do {                                             \
        va_list ap_;                                 \
        va_start(ap_, fmt);                          \
        vsnprintf(buf, sizeof buf, fmt, ap_);        \
        va_end(ap_);                                 \
    } while (0)

int zk_jwant(char *msg, size_t cap, const char *path, const char *fmt, ...)
{
    char what[256];
    ZK__VTEXT(what, fmt);
    if (msg && cap) snprintf(msg, cap, "%s: want %s", path, what);
    return -ZK_JF_TYPE;
}

int zk_jsize(char *msg, size_t cap, const char *path, long got, const char *fmt, ...)
{
    char what[256];
    ZK__VTEXT(what, fmt);
    if (msg && cap) snprintf(msg, cap, "%s: want %s, got %ld", path, what, got);
    return -ZK_JF_SIZE;
}

int zk_jrange(char *msg, size_t cap, const char *path, const char *value, const char *fmt, ...)
{
    char rule[512];
    ZK__VTEXT(rule, fmt);
    if (msg && cap) snprintf(msg, cap, "%s: %s must be %s", path, value, rule);
    return -ZK_JF_RANGE;
}

void zk_jcount(char *buf, size_t cap, int nmin, int nmax)
{
    if (nmin == nmax) snprintf(buf, cap, "%d", nmin);
    else if (nmin <= 0) snprintf(buf, cap, "at most %d", nmax);
    else if (nmax == nmin + 1) snprintf(buf, cap, "%d or %d", nmin, nmax);
    else snprintf(buf, cap, "%d to %d", nmin, nmax);
}

/* The readers' paths and wants are written only for a fault: a request's
 * hundreds of numbers cost no formatting when they are right. */
static int zk__nums_fault(json_t *v, const char *name, int nmin, int nmax, char *msg, size_t cap)
{
    char count[48], want[80];
    zk_jcount(count, sizeof count, nmin, nmax);
    snprintf(want, sizeof want, "an array of %s numbers", count);
    if (!v) return zk_jmissing(msg, cap, name, want);
    if (!json_is_array(v)) return zk_jwant(msg, cap, name, "%s", want);
    return zk_jsize(msg, cap, name, (long)json_array_size(v), "%s", want);
}

/* v is an array of nmin .. nmax numbers; its path is name, or name[row]
 * when row >= 0 (a row of zk_jrows). */
static int zk__nums(json_t *v, const char *name, int row, double *out, int nmin, int nmax, int *got,
                    char *msg, size_t cap)
{
    size_t n = json_is_array(v) ? json_array_size(v) : 0;
    char path[128], sub[160];
    if (!json_is_array(v) || n < (size_t)(nmin > 0 ? nmin : 0) || n > (size_t)nmax) {
        if (row >= 0) snprintf(path, sizeof path, "%s[%d]", name, row);
        return zk__nums_fault(v, row >= 0 ? path : name, nmin, nmax, msg, cap);
    }
    for (size_t i = 0; i < n; i++) {
        json_t *e = json_array_get(v, i);
        if (json_is_number(e) && isfinite(json_number_value(e))) {
            out[i] = json_number_value(e);
            continue;
        }
        if (row >= 0) snprintf(path, sizeof path, "%s[%d]", name, row);
        snprintf(sub, sizeof sub, "%s[%zu]", row >= 0 ? path : name, i);
        return zk_jnumber(e, sub, &out[i], msg, cap);
    }
    if (got) *got = (int)n;
    return 0;
}

int zk_jnums_in(json_t *v, const char *name, double *out, int nmin, int nmax, int *got, char *msg,
                size_t cap)
{
    return zk__nums(v, name, -1, out, nmin, nmax, got, msg, cap);
}

int zk_jnums(json_t *v, const char *name, double *out, int n, char *msg, size_t cap)
{
    return zk__nums(v, name, -1, out, n, n, NULL, msg, cap);
}

int zk_jrows(json_t *v, const char *name, double *out, int rows, int n, char *msg, size_t cap)
{
    if (!json_is_array(v) || json_array_size(v) != (size_t)rows) {
        char want[64];
        snprintf(want, sizeof want, "an array of %d rows of %d numbers", rows, n);
        if (!v) return zk_jmissing(msg, cap, name, want);
        if (!json_is_array(v)) return zk_jwant(msg, cap, name, "%s", want);
        return zk_jsize(msg, cap, name, (long)json_array_size(v), "%s", want);
    }
    for (int r = 0; r < rows; r++) {
        int rc = zk__nums(json_array_get(v, (size_t)r), name, r, out + r * n, n, n, NULL, msg, cap);
        if (rc) return rc;
    }
    return 0;
}

int zk_jnumber(json_t *v, const char *name, double *out, char *msg, size_t cap)
{
    if (!v) return zk_jmissing(msg, cap, name, "a number");
    /* finite always (jansson refuses overflow); checked so that no reader
     * ever hands on a NaN */
    if (!json_is_number(v) || !isfinite(json_number_value(v))) return zk_jwant(msg, cap, name, "a number");
    *out = json_number_value(v);
    return 0;
}

int zk_jreal(json_t *v, const char *name, double lo, double hi, double *out, char *msg,
             size_t cap)
{
    double x;
    int rc = zk_jnumber(v, name, &x, msg, cap);
    if (rc) return rc;
    if (!(x >= lo && x <= hi)) {
        char val[32];
        zk_fmt_double(val, sizeof val, x);
        return zk_jrange(msg, cap, name, val, "within [%g, %g]", lo, hi);
    }
    *out = x;
    return 0;
}

int zk_jint(json_t *v, const char *name, int lo, int hi, int *out, char *msg, size_t cap)
{
    if (!v) return zk_jmissing(msg, cap, name, "an integer");
    if (!json_is_integer(v)) return zk_jwant(msg, cap, name, "an integer");
    json_int_t x = json_integer_value(v);
    if (x < lo || x > hi) {
        char val[32];
        snprintf(val, sizeof val, "%lld", (long long)x);
        return zk_jrange(msg, cap, name, val, "within [%d, %d]", lo, hi);
    }
    *out = (int)x;
    return 0;
}

int zk_jbool(json_t *v, const char *name, int *out, char *msg, size_t cap)
{
    if (!v) return zk_jmissing(msg, cap, name, "true or false");
    if (!json_is_boolean(v)) return zk_jwant(msg, cap, name, "true or false");
    *out = json_is_true(v);
    return 0;
}

int zk_jlist(json_t *v, const char *name, long min, long max, const char *what, long *n, char *msg,
             size_t cap)
{
    long got = json_is_array(v) ? (long)json_array_size(v) : -1;
    if (got >= min && got <= max) {
        *n = got;
        return 0;
    }
    char count[48], want[96];
    zk_jcount(count, sizeof count, (int)min, (int)max);
    snprintf(want, sizeof want, "an array of %s %s", count, what);
    if (!v) return zk_jmissing(msg, cap, name, want);
    if (!json_is_array(v)) return zk_jwant(msg, cap, name, "%s", want);
    return zk_jsize(msg, cap, name, got, "%s", want);
}

int zk_jarray(json_t *v, const char *name, long max, const char *what, long *n, char *msg,
              size_t cap)
{
    return zk_jlist(v, name, 0, max, what, n, msg, cap);
}

int zk_jknown(json_t *o, const char *where, const char *const *known, char *msg, size_t cap)
{
    const char *key;
    json_t *v;
    json_object_foreach(o, key, v) {
        int ok = 0;
        for (int i = 0; known[i] && !ok; i++) ok = strcmp(key, known[i]) == 0;
        if (!ok) {
            if (msg && cap) snprintf(msg, cap, "%s: unknown key '%s'", where, key);
            return -ZK_JF_UNKNOWN;
        }
    }
    return 0;
}

int zk_jobject(json_t *v, const char *name, const char *const *known, char *msg, size_t cap)
{
    if (!v) return zk_jmissing(msg, cap, name, "an object");
    if (!json_is_object(v)) return zk_jwant(msg, cap, name, "an object");
    return zk_jknown(v, name, known, msg, cap);
}

json_t *zk_jmember(json_t *o, const char *prefix, const char *key, char *name, size_t namecap)
{
    snprintf(name, namecap, "%s%s", prefix, key);
    return json_object_get(o, key);
}

/* The line and column (1-based, as jansson counts) of the first value in
 * text: where a root that is not an object starts. */
static void zk__root_at(const char *text, size_t len, int *line, int *col)
{
    *line = 1;
    *col = 1;
    for (size_t i = 0; i < len && strchr(" \t\r\n", text[i]); i++) {
        if (text[i] == '\n') {
            ++*line;
            *col = 1;
        } else {
            ++*col;
        }
    }
}

json_t *zk_jload(const char *text, size_t len, char *msg, size_t cap)
{
    json_error_t je;
    json_t *root = json_loadb(text, len, JSON_REJECT_DUPLICATES, &je);
    if (!root) {
        if (msg && cap) snprintf(msg, cap, "JSON line %d column %d: %s", je.line, je.column, je.text);
        return NULL;
    }
    if (!json_is_object(root)) {
        int line, col;
        zk__root_at(text, len, &line, &col);
        json_decref(root);
        if (msg && cap) snprintf(msg, cap, "JSON line %d column %d: want an object", line, col);
        return NULL;
    }
    return root;
}

/* tools/common/json_util.c - see json_util.h. */
#include "common/json_util.h"
#include "common/fmt.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int zk_jnums(json_t *v, const char *name, double *out, int n, char *msg, size_t cap)
{
    if (!json_is_array(v) || json_array_size(v) != (size_t)n)
        return zk_fail_msg(msg, cap, "%s: want an array of %d numbers", name, n);
    for (int i = 0; i < n; i++) {
        json_t *e = json_array_get(v, (size_t)i);
        if (!json_is_number(e) || !isfinite(json_number_value(e)))
            return zk_fail_msg(msg, cap, "%s[%d]: not a finite number", name, i);
        out[i] = json_number_value(e);
    }
    return 0;
}

int zk_jrows(json_t *v, const char *name, double *out, int rows, int n, char *msg, size_t cap)
{
    if (!json_is_array(v) || json_array_size(v) != (size_t)rows)
        return zk_fail_msg(msg, cap, "%s: want %d rows of %d numbers", name, rows, n);
    char sub[96];
    for (int r = 0; r < rows; r++) {
        snprintf(sub, sizeof sub, "%s[%d]", name, r);
        if (zk_jnums(json_array_get(v, (size_t)r), sub, out + r * n, n, msg, cap)) return -1;
    }
    return 0;
}

int zk_jreal(json_t *v, const char *name, double lo, double hi, double *out, char *msg,
             size_t cap)
{
    if (!json_is_number(v) || !isfinite(json_number_value(v)))
        return zk_fail_msg(msg, cap, "%s: not a finite number", name);
    double x = json_number_value(v);
    if (x < lo || x > hi)
        return zk_fail_msg(msg, cap, "%s: %g is outside [%g, %g]", name, x, lo, hi);
    *out = x;
    return 0;
}

int zk_jint(json_t *v, const char *name, int lo, int hi, int *out, char *msg, size_t cap)
{
    if (!json_is_integer(v)) return zk_fail_msg(msg, cap, "%s: not an integer", name);
    json_int_t x = json_integer_value(v);
    if (x < lo || x > hi)
        return zk_fail_msg(msg, cap, "%s: %lld is outside [%d, %d]", name, (long long)x, lo, hi);
    *out = (int)x;
    return 0;
}

int zk_jknown(json_t *o, const char *where, const char *const *known, char *msg, size_t cap)
{
    const char *key;
    json_t *v;
    json_object_foreach(o, key, v) {
        int ok = 0;
        for (int i = 0; known[i] && !ok; i++) ok = strcmp(key, known[i]) == 0;
        if (!ok) return zk_fail_msg(msg, cap, "%s: unknown key '%s'", where, key);
    }
    return 0;
}

json_t *zk_jload(const char *text, size_t len, char *msg, size_t cap)
{
    json_error_t je;
    json_t *root = json_loadb(text, len, JSON_REJECT_DUPLICATES, &je);
    if (!root) {
        /* as the requests' reader says it (json_io.c): line and column */
        zk_fail_msg(msg, cap, "JSON line %d column %d: %s", je.line, je.column, je.text);
        return NULL;
    }
    if (!json_is_object(root)) {
        json_decref(root);
        zk_fail_msg(msg, cap, "not a JSON object");
        return NULL;
    }
    return root;
}

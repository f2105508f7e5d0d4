/* tools/common/json_util.h - small jansson readers for the setup files: fixed-size
 * number arrays and bounded scalars, each error naming the key. */
#ifndef ZK_TOOLS_JSON_UTIL_H
#define ZK_TOOLS_JSON_UTIL_H

#include <jansson.h>
#include <stddef.h>

/* v is an array of exactly n finite numbers. 0, or -1 with msg. */
int zk_jnums(json_t *v, const char *name, double *out, int n, char *msg, size_t cap);
/* v is an array of rows arrays of n finite numbers each. */
int zk_jrows(json_t *v, const char *name, double *out, int rows, int n, char *msg, size_t cap);
/* v is a finite number in [lo, hi]. */
int zk_jreal(json_t *v, const char *name, double lo, double hi, double *out, char *msg,
             size_t cap);
/* v is an integer in [lo, hi]. */
int zk_jint(json_t *v, const char *name, int lo, int hi, int *out, char *msg, size_t cap);
/* Every key of object o is in the NULL-terminated list known. */
int zk_jknown(json_t *o, const char *where, const char *const *known, char *msg, size_t cap);
/* Parses text as a JSON object (duplicates refused); NULL with msg (a
 * syntax error as "JSON line L column C: ...", as requests give it). */
json_t *zk_jload(const char *text, size_t len, char *msg, size_t cap);

#endif

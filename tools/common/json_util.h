/* tools/common/json_util.h - the tools' one set of jansson readers (requests,
 * job files, calibration setups, cells) and the one wording of their faults
 * (docs/reference.md, "JSON readers' messages"):
 *   syntax        JSON line L column C: <jansson's text>
 *   missing key   <path>: missing (want <what>)
 *   wrong type    <path>: want <what>
 *   wrong size    <path>: want <what>, got <count>
 *   out of range  <path>: <value> must be <rule>
 *   unknown key   <where>: unknown key '<key>'
 * <path> is the key path (walls[2].face, request.max_feval): jansson keeps
 * no positions for values, so only a syntax error (and a root that is not
 * an object) has a line and column. A number is always finite: jansson
 * refuses 1e400 as a syntax error, so "non-finite" is never a value fault.
 * Each reader returns 0, or -(its zk_jfault) with msg (so "< 0" and
 * "nonzero" tests both hold); v NULL is the missing key. */
#ifndef ZK_TOOLS_JSON_UTIL_H
#define ZK_TOOLS_JSON_UTIL_H

#include <jansson.h>
#include <stddef.h>

typedef enum zk_jfault {
    ZK_JF_SYNTAX = 1,
    ZK_JF_MISSING,
    ZK_JF_TYPE,
    ZK_JF_SIZE,
    ZK_JF_RANGE,
    ZK_JF_UNKNOWN
} zk_jfault;

/* The wordings; each returns -(its kind). */
int zk_jmissing(char *msg, size_t cap, const char *path, const char *want);
int zk_jwant(char *msg, size_t cap, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
int zk_jsize(char *msg, size_t cap, const char *path, long got, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
/* value: the offending value as text (zk_fmt_double's shortest form, with
 * its unit if any); fmt: the rule ("within [1, 100]", ">= 0"). */
int zk_jrange(char *msg, size_t cap, const char *path, const char *value, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

/* "an array of 3" / "5 or 6" / "1 to 16" / "at most 32": the count part of
 * an array's want, for nmin .. nmax entries (nmin 0: at most nmax). */
void zk_jcount(char *buf, size_t cap, int nmin, int nmax);

/* v is an array of exactly n finite numbers. */
int zk_jnums(json_t *v, const char *name, double *out, int n, char *msg, size_t cap);
/* v is an array of nmin .. nmax finite numbers (count in *got, may be NULL). */
int zk_jnums_in(json_t *v, const char *name, double *out, int nmin, int nmax, int *got, char *msg,
                size_t cap);
/* v is an array of rows arrays of n finite numbers each. */
int zk_jrows(json_t *v, const char *name, double *out, int rows, int n, char *msg, size_t cap);
/* v is a (finite) number. */
int zk_jnumber(json_t *v, const char *name, double *out, char *msg, size_t cap);
/* v is a finite number in [lo, hi]. */
int zk_jreal(json_t *v, const char *name, double lo, double hi, double *out, char *msg,
             size_t cap);
/* The widest integers the readers take where a rule (the library's
 * validation) judges the value afterwards: any of them fits an int. */
#define ZK_JINT_LIM 1000000000

/* v is an integer in [lo, hi]. */
int zk_jint(json_t *v, const char *name, int lo, int hi, int *out, char *msg, size_t cap);
/* v is true or false. */
int zk_jbool(json_t *v, const char *name, int *out, char *msg, size_t cap);
/* v is an array of min .. max entries (what: "walls"; min 0: at most
 * max); *n its size. Its want: "an array of 1 to 16 walls". */
int zk_jlist(json_t *v, const char *name, long min, long max, const char *what, long *n, char *msg,
             size_t cap);
/* v is an array of at most max entries (what: "poses"); *n its size. */
int zk_jarray(json_t *v, const char *name, long max, const char *what, long *n, char *msg,
              size_t cap);
/* Every key of object o is in the NULL-terminated list known. */
int zk_jknown(json_t *o, const char *where, const char *const *known, char *msg, size_t cap);
/* v is an object whose keys are all in known. */
int zk_jobject(json_t *v, const char *name, const char *const *known, char *msg, size_t cap);

/* Member key of o (NULL when absent), its path prefix+key into name. */
json_t *zk_jmember(json_t *o, const char *prefix, const char *key, char *name, size_t namecap);

/* Parses text as a JSON object (duplicates refused); NULL with msg (a
 * syntax error, or a root that is not an object, at its line and column). */
json_t *zk_jload(const char *text, size_t len, char *msg, size_t cap);

#endif

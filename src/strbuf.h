/* src/strbuf.h - private, allocation-free message builder for the core's
 * error messages (the core may not use stdio). Always NUL-terminates and
 * silently truncates at the caller's capacity. */
#ifndef ZK_STRBUF_H
#define ZK_STRBUF_H

#include <stddef.h>

typedef struct zk__sb_t {
    char *buf;
    size_t cap;
    size_t len;
    int full;   /* a byte did not fit: nothing more is appended */
} zk__sb_t;

void zk__sb_init(zk__sb_t *sb, char *buf, size_t cap); /* buf may be NULL */
void zk__sb_str(zk__sb_t *sb, const char *s);
void zk__sb_strn(zk__sb_t *sb, const char *s, size_t n);
void zk__sb_int(zk__sb_t *sb, long v);
void zk__sb_num(zk__sb_t *sb, double v); /* like %.6g */
/* The shortest of %.15g, %.16g, %.17g that reads back to v (zero, the
 * infinities and NaN as zk__sb_num prints them): a
 * value named beside a bound it fails, so it is visibly on its wrong side. */
void zk__sb_exact(zk__sb_t *sb, double v);

#endif

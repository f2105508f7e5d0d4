/* tools/common/fmt.h - number formatting and parsing shared by the tools. */
#ifndef ZK_TOOLS_FMT_H
#define ZK_TOOLS_FMT_H

#include <stddef.h>

/* Shortest of %.15g / %.16g / %.17g that reads back to the same double. */
void zk_fmt_double(char *buf, size_t cap, double v);

/* Strict: the whole string is one finite number. Returns 0 on success. */
int zk_parse_double(const char *s, double *out);

/* Formats into msg (cap bytes; msg may be NULL) and returns -1: the tools'
 * one-line error messages. */
int zk_fail_msg(char *msg, size_t cap, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif

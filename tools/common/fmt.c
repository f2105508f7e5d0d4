/* tools/common/fmt.c - exact, short number output and strict number input. */
#include "common/fmt.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void zk_fmt_double(char *buf, size_t cap, double v)
{
    if (v == 0) v = 0; /* print -0 as 0 */
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, cap, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) return;
    }
}

int zk_parse_double(const char *s, double *out)
{
    char *end;
    if (!s || !*s) return -1;
    /* a plain decimal number: no leading blank (strtod skips it) and no
     * hexadecimal float (strtod reads 0x10 as 16) */
    if (isspace((unsigned char)*s) || strpbrk(s, "xX")) return -1;
    double v = strtod(s, &end);
    if (*end || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

int zk_fail_msg(char *msg, size_t cap, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (msg && cap) vsnprintf(msg, cap, fmt, ap);
    va_end(ap);
    return -1;
}

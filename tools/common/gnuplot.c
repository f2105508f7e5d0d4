/* tools/common/gnuplot.c - which gnuplot the tools run (gnuplot.h). */
#include "common/gnuplot.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

const char *zk_gnuplot_name(void)
{
    const char *g = getenv("ZK_GNUPLOT");
    return g && *g ? g : "gnuplot";
}

const char *zk_gnuplot_find(void)
{
    const char *g = zk_gnuplot_name();
    if (strchr(g, '/')) return access(g, X_OK) == 0 ? g : NULL;
    const char *path = getenv("PATH");
    char buf[4096];
    for (const char *p = path ? path : "/usr/bin:/bin"; *p;) {
        size_t n = strcspn(p, ":");
        if (n > 0 && n + strlen(g) + 2 < sizeof buf) {
            snprintf(buf, sizeof buf, "%.*s/%s", (int)n, p, g);
            if (access(buf, X_OK) == 0) return g;
        }
        p += n;
        if (*p == ':') p++;
    }
    return NULL;
}

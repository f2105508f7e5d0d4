/* tools/common/io.c - whole-file reads and checked output streams (see io.h). */
#include "common/io.h"
#include "common/opt.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

char *zk_read_file(const char *path, size_t *len, char *msg, size_t cap)
{
    FILE *f = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    if (!f) {
        snprintf(msg, cap, "cannot open %s: %s", path, strerror(errno));
        return NULL;
    }
    int big = 0, rerr = 0;
    size_t n = 0, size = 1 << 16;
    char *buf = malloc(size);
    while (buf) {
        errno = 0;
        size_t r = fread(buf + n, 1, size - n - 1, f);
        if (ferror(f) && !rerr) rerr = errno ? errno : EIO; /* the reason, e.g. EISDIR */
        n += r;
        if (n < size - 1) break;
        if (size >= (64u << 20)) { free(buf); buf = NULL; big = 1; break; }
        char *nb = realloc(buf, size * 2);
        if (!nb) { free(buf); buf = NULL; break; }
        buf = nb;
        size *= 2;
    }
    int err = ferror(f);
    if (f != stdin) fclose(f);
    if (!buf) {
        snprintf(msg, cap, "%s: %s", path, big ? "larger than 64 MiB" : "out of memory");
        return NULL;
    }
    if (err) {
        free(buf);
        snprintf(msg, cap, "cannot read %s: %s", path, strerror(rerr ? rerr : EIO));
        return NULL;
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

static void zk__close_fail(const char *name, const char *path, int err)
{
    /* err 0: an earlier write failed and its errno is gone */
    if (err) fprintf(stderr, "%s: %s: write error: %s\n", name, path, strerror(err));
    else fprintf(stderr, "%s: %s: write error\n", name, path);
    exit(ZK_EXIT_BADINPUT);
}

void zk_close_or_die(const char *name, FILE *f, const char *path)
{
    int failed = ferror(f);
    errno = 0;
    /* the flush comes first: a full device reports only when the buffer goes */
    if (f == stdout || f == stderr) failed |= fflush(f) != 0;
    else failed |= fclose(f) != 0;
    if (failed) zk__close_fail(name, path, errno);
}

FILE *zk_open_or_die(const char *name, const char *path)
{
    if (strcmp(path, "-") == 0) return stdout;
    FILE *f = fopen(path, "w");
    if (!f) zk_opt_die(name, "cannot write %s: %s", path, strerror(errno));
    return f;
}

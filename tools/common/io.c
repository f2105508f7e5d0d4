/* tools/common/io.c - whole-file reads and checked output streams (see io.h). */
#include "common/io.h"
#include "common/opt.h"

#include <errno.h>
#include <limits.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *zk__kind(mode_t m)
{
    return S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) ? "a character device" : S_ISBLK(m) ? "a block device"
           : S_ISSOCK(m) ? "a socket" : "not a file";
}

/* Opens path for reading without blocking: opening a FIFO blocks until a
 * writer comes (and reading a device may never end), so the file must be
 * regular (a directory reads as EISDIR, as before). */
static FILE *zk__open_regular(const char *path, size_t max, char *msg, size_t cap)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        snprintf(msg, cap, "cannot open %s: %s", path, strerror(errno));
        return NULL;
    }
    struct stat st;
    const char *why = NULL;
    char size[64];
    if (fstat(fd, &st)) why = strerror(errno);
    else if (S_ISDIR(st.st_mode)) why = strerror(EISDIR);
    else if (!S_ISREG(st.st_mode)) {
        snprintf(size, sizeof size, "not a regular file (%s)", zk__kind(st.st_mode));
        why = size;
    } else if ((unsigned long long)st.st_size > max) {
        zk_read_too_big(path, max, msg, cap);
        close(fd);
        return NULL;
    }
    FILE *f = why ? NULL : fdopen(fd, "rb");
    if (!f) {
        snprintf(msg, cap, "cannot read %s: %s", path, why ? why : strerror(errno));
        close(fd);
        return NULL;
    }
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    return f;
}

void zk_read_too_big(const char *path, size_t max, char *msg, size_t cap)
{
    if (max && max % (1u << 20) == 0) snprintf(msg, cap, "%s: larger than %zu MiB", path, max >> 20);
    else snprintf(msg, cap, "%s: larger than %zu bytes", path, max);
}

char *zk_read_file_max(const char *path, size_t max, size_t *len, char *msg, size_t cap)
{
    FILE *f = strcmp(path, "-") == 0 ? stdin : zk__open_regular(path, max, msg, cap);
    if (!f) return NULL;
    int rerr = 0;
    /* room for max + 1 bytes (one more than allowed tells "larger") and the NUL */
    size_t n = 0, size = max + 2 < (1u << 16) ? max + 2 : (1u << 16);
    char *buf = malloc(size);
    while (buf && n <= max) {
        if (n == size - 1) {
            size_t ns = size > max + 2 - size ? max + 2 : size * 2;
            char *nb = realloc(buf, ns);
            if (!nb) { free(buf); buf = NULL; break; }
            buf = nb;
            size = ns;
        }
        errno = 0;
        size_t r = fread(buf + n, 1, size - 1 - n, f);
        if (ferror(f) && !rerr) rerr = errno ? errno : EIO; /* the reason, e.g. EIO */
        n += r;
        if (r == 0 || feof(f) || ferror(f)) break;
    }
    int err = ferror(f);
    if (f != stdin) fclose(f);
    if (!buf) {
        snprintf(msg, cap, "%s: out of memory", path);
        return NULL;
    }
    if (err) {
        free(buf);
        snprintf(msg, cap, "cannot read %s: %s", path, strerror(rerr ? rerr : EIO));
        return NULL;
    }
    if (n > max) {
        free(buf);
        zk_read_too_big(path, max, msg, cap);
        return NULL;
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

char *zk_read_file(const char *path, size_t *len, char *msg, size_t cap)
{
    return zk_read_file_max(path, ZK_READ_MAX, len, msg, cap);
}

static void zk__close_fail(const char *name, const char *path, int err)
{
    /* err 0: an earlier write failed and its errno is gone */
    if (err) zk_opt_die(name, "%s: write error: %s", path, strerror(err));
    zk_opt_die(name, "%s: write error", path);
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

/* The directory part of path ("." for none) into dir. */
static void zk__dirname(const char *path, char *dir, size_t cap)
{
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(dir, cap, ".");
    else if (slash == path) snprintf(dir, cap, "/");
    else snprintf(dir, cap, "%.*s", (int)(slash - path), path);
}

FILE *zk_open_atomic(const char *name, const char *path, zk_atomic_t *a)
{
    a->tmp[0] = '\0';
    snprintf(a->dest, sizeof a->dest, "%s", path);
    if (strcmp(path, "-") == 0) return stdout;
    struct stat st;
    /* /dev/null, /dev/full, a FIFO: written in place (never renamed over) */
    int exists = stat(path, &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) return zk_open_or_die(name, path);
    char real[PATH_MAX];
    if (realpath(path, real)) snprintf(a->dest, sizeof a->dest, "%s", real); /* a symlink's file */
    const char *slash = strrchr(a->dest, '/');
    char dir[PATH_MAX];
    zk__dirname(a->dest, dir, sizeof dir);
    for (int k = 0; k < 100; k++) {
        int w = snprintf(a->tmp, sizeof a->tmp, "%s/.%s.%ld.%d.tmp", dir,
                         slash ? slash + 1 : a->dest, (long)getpid(), k);
        if (w < 0 || (size_t)w >= sizeof a->tmp) zk_opt_die(name, "cannot write %s: path too long", path);
        int fd = open(a->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno == EEXIST) continue;
        if (fd >= 0 && exists) {
            /* the file that replaces it keeps its mode and, where the
             * writer may, its group (a cell's group-readable model stays
             * readable to zkd's group) */
            if (fchmod(fd, st.st_mode & 07777) != 0) { /* keeps the umask's mode */ }
            if (fchown(fd, (uid_t)-1, st.st_gid) != 0) { /* not a member of it: the writer's group */ }
        }
        FILE *f = fd < 0 ? NULL : fdopen(fd, "w");
        if (f) return f;
        int e = errno;
        if (fd >= 0) { close(fd); unlink(a->tmp); }
        zk_opt_die(name, "cannot write %s: %s (the file is replaced atomically: a temporary file in its "
                         "directory, then a rename, so the directory must be writable)", path, strerror(e));
    }
    zk_opt_die(name, "cannot write %s: no free temporary name like %s", path, a->tmp);
    return NULL;
}

void zk_commit_atomic(const char *name, FILE *f, zk_atomic_t *a)
{
    if (!a->tmp[0]) { /* stdout or a device: a checked close */
        zk_close_or_die(name, f, f == stdout ? "stdout" : a->dest);
        return;
    }
    int failed = ferror(f) || fflush(f) != 0;
    int e = failed ? errno : 0;
    if (!failed && fsync(fileno(f)) != 0) failed = 1, e = errno;
    if (fclose(f) != 0 && !failed) failed = 1, e = errno;
    if (!failed && rename(a->tmp, a->dest) != 0) failed = 1, e = errno;
    if (failed) {
        unlink(a->tmp); /* the old file stays as it was */
        zk__close_fail(name, a->dest, e);
    }
    /* the rename itself is durable once the directory is */
    char dir[PATH_MAX];
    zk__dirname(a->dest, dir, sizeof dir);
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        fsync(dfd);
        close(dfd);
    }
}

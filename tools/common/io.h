/* tools/common/io.h - the tools' files: whole-file reads ("-" is standard
 * input; any other path must be a regular file, and no larger than the
 * reader's limit), checked output streams (every write error is fatal,
 * naming the file) and atomic writes (temporary file, fsync, rename). */
#ifndef ZK_TOOLS_IO_H
#define ZK_TOOLS_IO_H

#include <limits.h>
#include <stddef.h>
#include <stdio.h>

/* The size limit of zk_read_file(): a file of exactly 64 MiB is read. */
#define ZK_READ_MAX ((size_t)64 << 20)

/* Reads a whole file (or "-" for stdin) of at most max bytes into a
 * malloc'ed NUL-terminated buffer; NULL with msg naming the path once on
 * failure: "cannot open PATH: REASON", "cannot read PATH: REASON" (REASON
 * "Is a directory", "not a regular file (a FIFO)", ...: checked before
 * reading, so a FIFO never blocks), "PATH: larger than N MiB" (more than
 * max bytes), "PATH: out of memory". */
char *zk_read_file_max(const char *path, size_t max, size_t *len, char *msg, size_t msglen);

/* zk_read_file_max(path, ZK_READ_MAX, ...). */
char *zk_read_file(const char *path, size_t *len, char *msg, size_t msglen);

/* "PATH: larger than N MiB" (N bytes if max is not whole MiB) into msg. */
void zk_read_too_big(const char *path, size_t max, char *msg, size_t msglen);

/* Checked close of an output stream: ferror, then fflush (stdout) or fclose
 * (a file). On failure "NAME: PATH: write error: REASON" on stderr, exit 2.
 * path names the stream in the message ("stdout" for stdout). */
void zk_close_or_die(const char *name, FILE *f, const char *path);

/* fopen(path, "w") or "NAME: cannot write PATH: REASON", exit 2; "-" is
 * stdout. */
FILE *zk_open_or_die(const char *name, const char *path);

/* An output file written atomically: a reader sees the old file or the
 * whole new one, never a part (a model that zkd may reload at any time). */
typedef struct zk_atomic_t {
    char dest[PATH_MAX]; /* the file (a symlink's target) */
    char tmp[PATH_MAX];  /* DIR/.NAME.PID.K.tmp beside it; "" when written in place */
} zk_atomic_t;

/* Opens a temporary file in path's directory (mode 0666 less the umask);
 * "-" is stdout and an existing non-regular file (/dev/null, a FIFO) is
 * written in place. "NAME: cannot write PATH: REASON", exit 2. */
FILE *zk_open_atomic(const char *name, const char *path, zk_atomic_t *a);

/* Flushes, fsyncs and closes f, then renames the temporary file over the
 * destination (and fsyncs the directory). On any failure the temporary
 * file is removed, the old file is left as it was, and "NAME: PATH: write
 * error: REASON" goes to stderr, exit 2 (stdout: zk_close_or_die). */
void zk_commit_atomic(const char *name, FILE *f, zk_atomic_t *a);

#endif

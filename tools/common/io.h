/* tools/common/io.h - the tools' files: whole-file reads ("-" is standard
 * input) and checked output streams (every write error is fatal, naming the
 * file). */
#ifndef ZK_TOOLS_IO_H
#define ZK_TOOLS_IO_H

#include <stddef.h>
#include <stdio.h>

/* Reads a whole file (or "-" for stdin) into a malloc'ed NUL-terminated
 * buffer; NULL with msg ("cannot open PATH: REASON", ...) on failure. */
char *zk_read_file(const char *path, size_t *len, char *msg, size_t msglen);

/* Checked close of an output stream: ferror, then fflush (stdout) or fclose
 * (a file). On failure "NAME: PATH: write error: REASON" on stderr, exit 2.
 * path names the stream in the message ("stdout" for stdout). */
void zk_close_or_die(const char *name, FILE *f, const char *path);

/* fopen(path, "w") or "NAME: cannot write PATH: REASON", exit 2; "-" is
 * stdout. */
FILE *zk_open_or_die(const char *name, const char *path);

#endif

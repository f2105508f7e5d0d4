/* tools/common/model_io.h - model files for the tools: load (read + the core's
 * strict parser and hash check) and write (exact %.17g numbers, degree
 * comments, the hash line; atomically to a file). */
#ifndef ZK_TOOLS_MODEL_IO_H
#define ZK_TOOLS_MODEL_IO_H

#include <stdio.h>
#include "zednik/model.h"

/* Loads path ("-": standard input; else a regular file of at most 1 MiB)
 * into *m. A file that cannot be opened or read: ZK_EINVAL with "cannot
 * open PATH: REASON", "cannot read PATH: not a regular file (a FIFO)" or
 * "PATH: larger than 1 MiB" in msg; a malformed one or one whose numbers
 * do not give its stated hash: the parser's status with "model PATH: line
 * N: ..." in msg. Callers print msg as it is. */
zk_status zk_tool_model_load(const char *path, zk_model_t *m, char *msg, size_t msglen);

/* zk_tool_model_load; warn (may be NULL) gets "" or, for a file that loads
 * but has no hash line, one line "model PATH: no hash line ...", for the
 * caller to print (the tools on stderr, zkd in its log at warn). */
zk_status zk_tool_model_load_warn(const char *path, zk_model_t *m, char *msg, size_t msglen,
                                  char *warn, size_t warnlen);

/* Writes m in the text format, `hash = ` zk_model_hash(m) right after
 * `format`; returns 0, or -1 on a write error. */
int zk_tool_model_write(FILE *f, const zk_model_t *m);

/* Writes m to path ("-": stdout) atomically (zk_open_atomic); a failure is
 * "NAME: ...", exit 2. */
void zk_tool_model_save(const char *name, const char *path, const zk_model_t *m);

#endif

/* tools/common/model_io.h - model files for the tools: load (read + the core's
 * strict parser) and write (exact %.17g numbers, degree comments). */
#ifndef ZK_TOOLS_MODEL_IO_H
#define ZK_TOOLS_MODEL_IO_H

#include <stdio.h>
#include "zednik/model.h"

/* Loads path ("-": standard input) into *m. A file that cannot be opened or
 * read: ZK_EINVAL with "cannot open PATH: REASON" in msg; a malformed one:
 * the parser's status with "model PATH: line N: ..." in msg. Callers print
 * msg as it is. */
zk_status zk_tool_model_load(const char *path, zk_model_t *m, char *msg, size_t msglen);

/* Writes m in the text format; returns 0, or -1 on a write error. */
int zk_tool_model_write(FILE *f, const zk_model_t *m);

#endif

/* tools/common/json_io.h - the JSON request and response of SPEC 6.2 (jansson).
 * Decoding is strict: unknown fields, wrong types, wrong array sizes and
 * arrays beyond the library's maxima are errors that name the field. */
#ifndef ZK_TOOLS_JSON_IO_H
#define ZK_TOOLS_JSON_IO_H

#include <stddef.h>
#include <stdio.h>
#include "zednik/zednik.h"
#include "common/io.h"

/* Decodes text into req (defaults first, from the model). Does not run
 * zk_request_validate. ZK_EPARSE / ZK_ESIZE / ZK_ERANGE with msg. */
zk_status zk_json_read_request(const char *text, size_t len, const zk_model_t *m,
                               zk_request_t *req, char *msg, size_t msglen);

/* The response as one line of JSON (malloc'ed); non-finite numbers are
 * written as null. */
char *zk_json_response(const zk_response_t *resp);

/* The request as JSON (malloc'ed), e.g. to save generated requests. */
char *zk_json_request(const zk_request_t *req);

#endif

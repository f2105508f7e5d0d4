/* src/request_priv.h - private helpers shared by the request consumers. */
#ifndef ZK_REQUEST_PRIV_H
#define ZK_REQUEST_PRIV_H

#include "zednik/ik.h"
#include "zednik/request.h"

/* The configuration of pose i ('-' when the request has none). */
zk_config zk__config_at(const zk_request_t *r, int i);

#endif

/* src/request_priv.h - private helpers shared by the request consumers. */
#ifndef ZK_REQUEST_PRIV_H
#define ZK_REQUEST_PRIV_H

#include "zednik/ik.h"
#include "zednik/request.h"

/* The configuration of pose i ('-' when the request has none). */
zk_config zk__config_at(const zk_request_t *r, int i);

/* The exact interval (SPEC 4, exact mode) of group g inside the request's
 * bounds: the intersection of its poses' admissible runs. 0 when a pose
 * has none or the runs do not meet. */
int zk__group_exact(const zk_model_t *m, const zk_request_t *r, int g, double *lo, double *hi);

#endif

/* tools/lcm/lcm_client.h - the client side of zkd's protocol, shared by
 * `zk send` and `zk wall --lcm`: publish a request, wait for the response
 * with its request_id, retry with the same id (zkd answers repeats from its
 * cache). */
#ifndef ZK_TOOLS_LCM_CLIENT_H
#define ZK_TOOLS_LCM_CLIENT_H

#include <lcm/lcm.h>
#include "lcm/lcm_conv.h"

typedef struct zk_lcm_client_t {
    lcm_t *lcm;
    lcm_subscription_t *sub;
    const char *channel; /* requests */
    const char *reply;   /* "" or the reply channel */
    int64_t want;
    int got;
    zk_response_t *resp;
} zk_lcm_client_t;

/* 0, or -1 when LCM cannot be opened at url (NULL: the default). */
int zk_lcm_client_open(zk_lcm_client_t *c, const char *url, const char *channel,
                       const char *reply_channel);

/* Sends req as request id; waits up to timeout seconds in all, split over
 * retries + 1 tries. 0 with *resp filled, or -1 on timeout. */
int zk_lcm_client_call(zk_lcm_client_t *c, const zk_request_t *req, int64_t id, double timeout,
                       int retries, zk_response_t *resp);

void zk_lcm_client_close(zk_lcm_client_t *c);

#endif

/* tools/lcm/lcm_client.c - the client side of zkd's protocol (lcm_client.h). */
#include "lcm/lcm_client.h"
#include "common/clock.h"

#include <string.h>
#include <time.h>

static void zk__on_response(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    zk_lcm_client_t *c = user;
    zednik_optimize_response_t m;
    /* the layout first: the generated decoder leaks on a packet that ends
     * early and hands back strings without their NUL */
    if (zk_lcm_response_precheck(rb->data, rb->data_size) ||
        zednik_optimize_response_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0)
        return;
    if (m.request_id == c->want && !c->got && c->resp && zk_lcm_to_response(&m, c->resp) == ZK_OK)
        c->got = 1;
    zednik_optimize_response_t_decode_cleanup(&m);
}

int zk_lcm_client_open(zk_lcm_client_t *c, const char *url, const char *channel,
                       const char *reply_channel)
{
    memset(c, 0, sizeof *c);
    c->lcm = lcm_create(url);
    if (!c->lcm) return -1;
    c->channel = channel ? channel : ZK_CHANNEL_REQUEST;
    c->reply = reply_channel ? reply_channel : "";
    c->sub = lcm_subscribe(c->lcm, c->reply[0] ? c->reply : ZK_CHANNEL_RESPONSE, zk__on_response, c);
    if (!c->sub) {
        lcm_destroy(c->lcm);
        c->lcm = NULL;
        return -1;
    }
    lcm_subscription_set_queue_capacity(c->sub, 10000);
    return 0;
}

int zk_lcm_client_call(zk_lcm_client_t *c, const zk_request_t *req, int64_t id, double timeout,
                       int retries, zk_response_t *resp)
{
    static char cfg[ZK_MAX_POSES][2];
    static char *cfgp[ZK_MAX_POSES];
    zednik_optimize_request_t m;
    zk_lcm_from_request(req, id, c->reply, &m, cfg, cfgp);
    c->want = id;
    c->got = 0;
    c->resp = resp;
    for (int attempt = 0; attempt <= retries; attempt++) {
        zednik_optimize_request_t_publish(c->lcm, c->channel, &m);
        double end = zk_clock_now() + timeout / (retries + 1);
        while (!c->got) {
            double left = end - zk_clock_now();
            if (left <= 0) break;
            lcm_handle_timeout(c->lcm, (int)(left * 1e3) + 1);
        }
        if (c->got) return 0;
    }
    return -1;
}

void zk_lcm_client_close(zk_lcm_client_t *c)
{
    if (!c->lcm) return;
    lcm_unsubscribe(c->lcm, c->sub);
    lcm_destroy(c->lcm);
    c->lcm = NULL;
}

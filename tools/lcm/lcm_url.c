/* tools/lcm/lcm_url.c - LCM URLs (see lcm_url.h): the parse follows LCM
 * 1.3.1's lcm_parse_url and its udpm provider, but refuses what LCM only
 * warns about (an unknown key, a ttl that is not a number), since such a
 * URL would never open however long zkd waited. */
#include "lcm/lcm_url.h"

#include <arpa/inet.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *zk_lcm_url_resolve(const char *url, const char **from)
{
    const char *env = getenv("LCM_DEFAULT_URL");
    const char *f = "--lcm-url";
    if (!url || !url[0]) {
        url = env;
        f = "LCM_DEFAULT_URL";
    }
    if (!url || !url[0]) {
        url = ZK_LCM_DEFAULT_URL;
        f = "LCM's default";
    }
    if (from) *from = f;
    return url;
}

/* A whole decimal integer in [lo, hi]. */
static int zk__int(const char *s, size_t n, long lo, long hi)
{
    if (n == 0 || n > 10) return -1;
    long v = 0;
    for (size_t i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9') return -1;
        v = v * 10 + (s[i] - '0');
    }
    return v >= lo && v <= hi ? 0 : -1;
}

static int zk__udpm_network(const char *net, size_t n, const char *url, char *msg, size_t cap)
{
    if (n == 0) return 0; /* LCM's 239.255.76.67:7667 */
    const char *colon = memchr(net, ':', n);
    size_t alen = colon ? (size_t)(colon - net) : n;
    char addr[16];
    struct in_addr a;
    if (alen == 0 || alen >= sizeof addr) {
        snprintf(msg, cap, "LCM URL '%s': '%.*s' is not an IPv4 address", url, (int)alen, net);
        return -1;
    }
    memcpy(addr, net, alen);
    addr[alen] = '\0';
    if (inet_pton(AF_INET, addr, &a) != 1) {
        snprintf(msg, cap, "LCM URL '%s': '%s' is not an IPv4 address", url, addr);
        return -1;
    }
    if ((ntohl(a.s_addr) >> 28) != 0xe) {
        snprintf(msg, cap, "LCM URL '%s': %s is not a multicast address (224.0.0.0/4)", url, addr);
        return -1;
    }
    if (colon && zk__int(colon + 1, n - alen - 1, 1, 65535) != 0) {
        snprintf(msg, cap, "LCM URL '%s': port '%.*s' is not 1-65535", url, (int)(n - alen - 1), colon + 1);
        return -1;
    }
    return 0;
}

/* One KEY=VALUE of a udpm (mpudpm: nports too) URL. */
static int zk__udpm_arg(const char *kv, size_t n, int mp, const char *url, char *msg, size_t cap)
{
    const char *eq = memchr(kv, '=', n);
    size_t klen = eq ? (size_t)(eq - kv) : n;
    const char *v = eq ? eq + 1 : kv + n;
    size_t vlen = eq ? n - klen - 1 : 0;
    if (klen == 3 && memcmp(kv, "ttl", 3) == 0) {
        if (zk__int(v, vlen, 0, 255) == 0) return 0;
        snprintf(msg, cap, "LCM URL '%s': ttl '%.*s' is not 0-255", url, (int)vlen, v);
        return -1;
    }
    if (klen == 13 && memcmp(kv, "recv_buf_size", 13) == 0) {
        if (zk__int(v, vlen, 1, 2147483647L) == 0) return 0;
        snprintf(msg, cap, "LCM URL '%s': recv_buf_size '%.*s' is not a positive integer", url, (int)vlen, v);
        return -1;
    }
    if (mp && klen == 6 && memcmp(kv, "nports", 6) == 0) {
        if (zk__int(v, vlen, 1, 65535) == 0) return 0;
        snprintf(msg, cap, "LCM URL '%s': nports '%.*s' is not 1-65535", url, (int)vlen, v);
        return -1;
    }
    /* obsolete: LCM warns and ignores it */
    if (klen == 13 && memcmp(kv, "transmit_only", 13) == 0) return 0;
    snprintf(msg, cap, "LCM URL '%s': unknown option '%.*s' (%s takes ttl, recv_buf_size%s)", url, (int)klen, kv,
             mp ? "mpudpm" : "udpm", mp ? ", nports" : "");
    return -1;
}

/* LCM 1.3.1's providers; those that reach a network wait for it */
typedef struct zk__provider_t {
    const char *name;
    int udpm;  /* 1 udpm, 2 mpudpm: the network and keys checked here */
    int waits; /* a failure to open may pass: the network may come */
} zk__provider_t;

static const zk__provider_t zk__providers[] = {
    {"udpm", 1, 1}, {"mpudpm", 2, 1}, {"memq", 0, 0}, {"file", 0, 0}, {"tcpq", 0, 1},
};

/* The provider of url (NULL: no "://" or none of them); *net after "://". */
static const zk__provider_t *zk__provider(const char *url, const char **net)
{
    const char *sep = url ? strstr(url, "://") : NULL;
    if (!sep) return NULL;
    size_t plen = (size_t)(sep - url);
    *net = sep + 3;
    for (size_t i = 0; i < sizeof zk__providers / sizeof *zk__providers; i++)
        if (strlen(zk__providers[i].name) == plen && memcmp(url, zk__providers[i].name, plen) == 0)
            return &zk__providers[i];
    return NULL;
}

int zk_lcm_url_waits(const char *url)
{
    const char *net;
    const zk__provider_t *p = zk__provider(url, &net);
    return p && p->waits;
}

int zk_lcm_url_check(const char *url, char *msg, size_t cap)
{
    const char *net = NULL;
    const zk__provider_t *prov = zk__provider(url, &net);
    if (!net) {
        snprintf(msg, cap, "LCM URL '%s': not PROVIDER://NETWORK (e.g. %s)", url ? url : "", ZK_LCM_DEFAULT_URL);
        return -1;
    }
    if (!prov) {
        snprintf(msg, cap, "LCM URL '%s': unknown provider '%.*s' (udpm, mpudpm, memq, file, tcpq)", url,
                 (int)(net - 3 - url), url);
        return -1;
    }
    if (!prov->udpm) return 0; /* memq, file, tcpq: LCM checks their networks */
    size_t nlen = strcspn(net, "?");
    if (zk__udpm_network(net, nlen, url, msg, cap) != 0) return -1;
    /* LCM splits the rest at every '?' and '&'; empty pieces are ignored */
    const char *p = net + nlen;
    while (*p) {
        p++;
        size_t n = strcspn(p, "?&");
        if (n && zk__udpm_arg(p, n, prov->udpm == 2, url, msg, cap) != 0) return -1;
        p += n;
    }
    return 0;
}

int zk_lcm_url_option(const char *url, const char **used, const char **from, char *msg, size_t cap)
{
    if (url && !url[0]) {
        snprintf(msg, cap, "--lcm-url: empty (leave the option out for LCM_DEFAULT_URL or LCM's default)");
        return -1;
    }
    const char *f;
    const char *u = zk_lcm_url_resolve(url, &f);
    if (used) *used = u;
    if (from) *from = f;
    char inner[512];
    if (zk_lcm_url_check(u, inner, sizeof inner) == 0) return 0;
    snprintf(msg, cap, "%s: %s", f, inner);
    return -1;
}

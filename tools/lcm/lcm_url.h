/* tools/lcm/lcm_url.h - LCM URLs: the one in use (an option, else
 * LCM_DEFAULT_URL, else LCM's own default) and whether one is well formed.
 * lcm_create() returns NULL both for a malformed URL and for a network
 * that is not there yet (no multicast route); zkd must tell them apart: the
 * first is a bad option (exit 2), the second is waited for (SPEC 7). */
#ifndef ZK_TOOLS_LCM_URL_H
#define ZK_TOOLS_LCM_URL_H

#include <stddef.h>

/* LCM 1.3.1's default, used when neither an option nor LCM_DEFAULT_URL
 * gives one (lcm.h documents it, does not export it) */
#define ZK_LCM_DEFAULT_URL "udpm://239.255.76.67:7667?ttl=0"

/* The URL lcm_create(url) would use: url when non-empty, else the
 * environment's LCM_DEFAULT_URL when non-empty, else ZK_LCM_DEFAULT_URL.
 * *from (may be NULL) names where it came from: "--lcm-url",
 * "LCM_DEFAULT_URL" or "LCM's default". */
const char *zk_lcm_url_resolve(const char *url, const char **from);

/* 0 when url is well formed for LCM 1.3.1 as zednik uses it, else -1 with
 * msg naming the part: PROVIDER://NETWORK[?KEY=VALUE[&...]], providers
 * udpm, mpudpm, memq, file, tcpq; for udpm and mpudpm the network is empty
 * or a multicast IPv4 address (224.0.0.0/4) with an optional port 1-65535,
 * and the keys are ttl (0-255), recv_buf_size (a positive integer), for
 * mpudpm nports (1-65535), and the obsolete transmit_only (LCM ignores it). */
int zk_lcm_url_check(const char *url, char *msg, size_t cap);

/* The check of an --lcm-url option as every program makes it: url (NULL:
 * not given) resolved as zk_lcm_url_resolve does and checked; an empty
 * option is refused (it would silently mean the default). 0, or -1 with
 * msg naming where the URL came from ("--lcm-url: LCM URL 'X': ...",
 * "LCM_DEFAULT_URL: ..."). *used (may be NULL) is the URL in use, *from
 * where it came from. */
int zk_lcm_url_option(const char *url, const char **used, const char **from, char *msg, size_t cap);

/* 1 when a well-formed url that does not open yet may open later (a
 * network: udpm, mpudpm, tcpq), 0 when its failure is final (memq, file:
 * a log file that does not open is a bad option). */
int zk_lcm_url_waits(const char *url);

#endif

/* tools/lcm/lcm_wire.c - the prechecks of encoded LCM packets (see
 * lcm_wire.h): one walk over the generated layout tables, so that the
 * generated decoder, which leaks what it allocated when a packet ends
 * early (LCM 1.3.1), only ever sees packets it decodes completely; strings
 * must carry their terminating NUL. */
#include "lcm/lcm_wire.h"

#include <stdio.h>
#include <string.h>

/* what the request precheck reads before the walk lies in every packet */
_Static_assert(ZK__WREQ(OFF_n_poses) + 4 <= ZK__WREQ(PREFIX) && ZK__WREQ(OFF_n_groups) + 4 <= ZK__WREQ(PREFIX) &&
               ZK__WREQ(OFF_n_config) + 4 <= ZK__WREQ(PREFIX) && ZK__WREQ(OFF_n_obstacles) + 4 <= ZK__WREQ(PREFIX) &&
               ZK__WREQ(OFF_request_id) + 8 <= ZK__WREQ(PREFIX),
               "optimize_request_t: the counts and request_id must come before any variable-size field");
_Static_assert(ZK__WREQ(OFF_reply_channel) == ZK__WREQ(PREFIX),
               "optimize_request_t: reply_channel must be the first variable-size field");
/* ZK_LCM_REQUEST_MAX has a maximum for each of these */
_Static_assert(ZK__WREQ(NCOUNTS) == 4 && ZK__WREQ(NSTRINGS) == 1,
               "optimize_request_t: a new count or string field: give its maximum in ZK_LCM_REQUEST_MAX");
/* ... and for the strings of each array: configuration's one, no other */
_Static_assert(ZK__WREQ(STRS_n_poses) == 0 && ZK__WREQ(STRS_n_groups) == 0 && ZK__WREQ(STRS_n_config) == 1 &&
               ZK__WREQ(STRS_n_obstacles) == 0,
               "optimize_request_t: a new string array: give its maximum in ZK_LCM_REQUEST_MAX");
/* ZK_LCM_RESPONSE_MAX (lcm_wire.h) counts two arrays and three strings */
_Static_assert(ZK__WRSP(NCOUNTS) == 2 && ZK__WRSP(NSTRINGS) == 3 && ZK__WRSP(STRS_n_groups) == 0 &&
               ZK__WRSP(STRS_n_path) == 0,
               "optimize_response_t: a new count or string field: give its maximum in ZK_LCM_RESPONSE_MAX");

#define ZK__WIRE_COUNTS 8 /* count fields per message */
_Static_assert(ZK__WREQ(NCOUNTS) <= ZK__WIRE_COUNTS && ZK__WRSP(NCOUNTS) <= ZK__WIRE_COUNTS &&
               ZK_WIRE_zednik_status_t_NCOUNTS <= ZK__WIRE_COUNTS, "ZK__WIRE_COUNTS");

static const zk_wire_step zk__request_steps[] = {ZK__WREQ(STEPS)};
static const zk_wire_step zk__response_steps[] = {ZK__WRSP(STEPS)};
static const zk_wire_step zk__status_steps[] = {ZK_WIRE_zednik_status_t_STEPS};

static uint32_t zk__be32(const unsigned char *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
}

/* the fingerprint, request_id and 8-byte counts */
static uint64_t zk__be64(const unsigned char *p)
{
    return ((uint64_t)zk__be32(p) << 32) | zk__be32(p + 4);
}

/* a count field of 1, 2, 4 or 8 bytes, signed */
static int64_t zk__count(const unsigned char *p, size_t n)
{
    switch (n) {
    case 1: return (int8_t)p[0];
    case 2: return (int16_t)(((unsigned)p[0] << 8) | p[1]);
    case 4: return (int32_t)zk__be32(p);
    default: return (int64_t)zk__be64(p);
    }
}

typedef struct zk__walk_t {
    const unsigned char *p;
    size_t len, pos;
} zk__walk_t;

static int zk__take(zk__walk_t *w, size_t n)
{
    if (n > w->len - w->pos) return -1;
    w->pos += n;
    return 0;
}

static int zk__string(zk__walk_t *w)
{
    if (w->len - w->pos < 4) return -1;
    int32_t n = (int32_t)zk__be32(w->p + w->pos);
    w->pos += 4;
    if (n < 1 || n > 4096 || (size_t)n > w->len - w->pos) return -1;
    const unsigned char *c = w->p + w->pos;
    if (c[n - 1] != '\0') return -1;
    /* no NUL before the last byte; the short ones (configuration's "U")
     * without a call */
    if (n <= 8) {
        for (int32_t i = 0; i < n - 1; i++)
            if (!c[i]) return -1;
    } else if (memchr(c, '\0', (size_t)n - 1)) {
        return -1;
    }
    w->pos += (size_t)n;
    return 0;
}

/* 0 when p[0, len) holds the whole layout after the fingerprint: every
 * count in [0, max[c]] (no upper bound when max is NULL), every string
 * whole; else -1. Inlined into each precheck with its constant table and
 * unrolled, so the compiler folds the steps into straight-line code: it
 * runs per packet (zkd's receive thread, the flood). */
static inline __attribute__((always_inline)) int zk__walk(const zk_wire_step *steps, size_t nsteps,
                                                           const unsigned char *p, size_t len, const int64_t *max)
{
    int64_t count[ZK__WIRE_COUNTS] = {0};
    zk__walk_t w = {p, len, 8};
#pragma GCC unroll 64
    for (size_t i = 0; i < nsteps; i++) {
        const zk_wire_step *s = &steps[i];
        switch ((zk_wire_kind)s->kind) {
        case ZK_WIRE_FIXED:
            if (zk__take(&w, s->bytes)) return -1;
            break;
        case ZK_WIRE_COUNT:
            if (w.len - w.pos < s->bytes) return -1;
            count[s->count] = zk__count(p + w.pos, s->bytes);
            if (count[s->count] < 0 || (max && count[s->count] > max[s->count])) return -1;
            w.pos += s->bytes;
            break;
        case ZK_WIRE_STRING:
            if (zk__string(&w)) return -1;
            break;
        case ZK_WIRE_ARRAY: /* more elements than bytes left never fit (and would overflow) */
            if (s->bytes && ((uint64_t)count[s->count] > w.len - w.pos ||
                             zk__take(&w, (size_t)count[s->count] * s->bytes)))
                return -1;
            break;
        case ZK_WIRE_STRINGS:
            for (int64_t k = 0; k < count[s->count]; k++)
                if (zk__string(&w)) return -1;
            break;
        }
    }
    return 0;
}

#define ZK__WALK(steps, p, len, max) zk__walk(steps, sizeof steps / sizeof steps[0], p, len, max)

/* the packet's fingerprint (it has 8 bytes) */
static uint64_t zk__fingerprint(const unsigned char *p)
{
    return zk__be64(p);
}

/* -1 with msg unless the request's counts are within the maxima */
static int zk__request_counts(const unsigned char *p, char *msg, size_t cap)
{
    int32_t np = (int32_t)zk__be32(p + ZK__WREQ(OFF_n_poses)), ng = (int32_t)zk__be32(p + ZK__WREQ(OFF_n_groups));
    int32_t nc = (int32_t)zk__be32(p + ZK__WREQ(OFF_n_config)), no = (int32_t)zk__be32(p + ZK__WREQ(OFF_n_obstacles));
    if (np < 0 || np > ZK_MAX_POSES) { snprintf(msg, cap, "n_poses %d outside [0, %d]", np, ZK_MAX_POSES); return -1; }
    if (ng < 0 || ng > ZK_MAX_GROUPS) { snprintf(msg, cap, "n_groups %d outside [0, %d]", ng, ZK_MAX_GROUPS); return -1; }
    if (nc < 0 || nc > ZK_MAX_POSES) { snprintf(msg, cap, "n_config %d outside [0, %d]", nc, ZK_MAX_POSES); return -1; }
    if (no < 0) { snprintf(msg, cap, "n_obstacles %d is negative", no); return -1; }
    return 0;
}

/* -1 with msg unless the packet's length and fingerprint are a request's */
static int zk__request_envelope(const unsigned char *p, size_t len, char *msg, size_t cap)
{
    if (len < ZK__WREQ(PREFIX)) { snprintf(msg, cap, "packet of %zu bytes is too short", len); return -1; }
    if (len > ZK_LCM_REQUEST_MAX) {
        snprintf(msg, cap, "packet of %zu bytes is longer than the largest request (%d bytes)", len,
                 ZK_LCM_REQUEST_MAX);
        return -1;
    }
    uint64_t fp = zk__fingerprint(p);
    if (fp == (uint64_t)__zednik_optimize_request_t_get_hash()) return 0;
    /* the types of before SPEC 13's time_model: say what to do */
    if (fp == ZK_LCM_REQUEST_FP_BEFORE_TIME_MODEL)
        snprintf(msg, cap, "fingerprint 0x%016llx is zednik.optimize_request_t before time_model "
                 "(SPEC 13): regenerate the client's types from lcmtypes/",
                 (unsigned long long)ZK_LCM_REQUEST_FP_BEFORE_TIME_MODEL);
    else
        snprintf(msg, cap, "wrong fingerprint (not a zednik.optimize_request_t)");
    return -1;
}

int zk_lcm_request_precheck(const void *buf, size_t len, int64_t *id, char *msg, size_t cap)
{
    const unsigned char *p = buf;
    if (zk__request_envelope(p, len, msg, cap)) return -1;
    *id = (int64_t)zk__be64(p + ZK__WREQ(OFF_request_id));
    if (zk__request_counts(p, msg, cap)) return -1;
    if (ZK__WALK(zk__request_steps, p, len, NULL)) {
        snprintf(msg, cap, "truncated or malformed (%zu bytes, id %lld)", len, (long long)*id);
        return -1;
    }
    /* LCM 1.3.1 decodes an empty boolean array with memcpy(NULL, buf, 0)
     * (undefined behaviour); no request has zero groups, so it is answered
     * with the library's error before the decoder sees it */
    if (zk__be32(p + ZK__WREQ(OFF_n_groups)) == 0) {
        snprintf(msg, cap, "group_sizes: 0 groups; need at least one");
        return 1;
    }
    /* more obstacles than a request holds: answered, not decoded (the
     * decoder would allocate them all) */
    int32_t no = (int32_t)zk__be32(p + ZK__WREQ(OFF_n_obstacles));
    if (no > ZK_MAX_OBSTACLES) {
        snprintf(msg, cap, "n_obstacles: %d obstacles exceed the maximum %d", no, ZK_MAX_OBSTACLES);
        return 1;
    }
    return 0;
}

const char *zk_lcm_request_reply_channel(const void *buf)
{
    return (const char *)buf + ZK__WREQ(OFF_reply_channel) + 4; /* after the string's length */
}

int zk_lcm_response_precheck(const void *buf, size_t len)
{
    static const int64_t max[ZK__WRSP(NCOUNTS)] = {[ZK__WRSP(COUNT_n_groups)] = ZK_MAX_GROUPS,
                                                   [ZK__WRSP(COUNT_n_path)] = ZK_MAX_PATH};
    const unsigned char *p = buf;
    if (!buf || len < ZK__WRSP(PREFIX) || len > INT32_MAX) return -1;
    if (zk__fingerprint(p) != (uint64_t)__zednik_optimize_response_t_get_hash()) return -1;
    return ZK__WALK(zk__response_steps, p, len, max);
}

int zk_lcm_status_decode(const void *buf, size_t len, zednik_status_t *out)
{
    const unsigned char *p = buf;
    if (!buf || !out || len < ZK_WIRE_zednik_status_t_PREFIX || len > INT32_MAX) return -1;
    if (zk__fingerprint(p) != (uint64_t)__zednik_status_t_get_hash()) return -1;
    if (ZK__WALK(zk__status_steps, p, len, NULL)) return -1;
    return zednik_status_t_decode(buf, 0, (int)len, out) < 0 ? -1 : 0;
}

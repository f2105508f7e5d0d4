/* tools/lcm/lcm_wire.h - encoded LCM packets checked before lcm-gen's
 * decoder sees them (zkd's requests, the client's responses, zk status's
 * heartbeats), by walking the wire layout that tools/lcm/gen/lcm_wire_gen.c
 * generates from lcmtypes/ at build time (lcm_wire_layout.h, beside
 * lcm-gen's headers); and the largest packets, from the same layout. */
#ifndef ZK_TOOLS_LCM_WIRE_H
#define ZK_TOOLS_LCM_WIRE_H

#include <stddef.h>
#include <stdint.h>
#include "zednik/zednik.h"
#include "zednik_optimize_request_t.h"
#include "zednik_optimize_response_t.h"
#include "zednik_status_t.h"

/* the step kinds of lcm_wire_layout.h's tables: bytes of fixed-size
 * fields; an integer field that sizes later arrays (bytes wide); one
 * string (length, characters, NUL); count x bytes; count strings */
typedef enum { ZK_WIRE_FIXED, ZK_WIRE_COUNT, ZK_WIRE_STRING, ZK_WIRE_ARRAY, ZK_WIRE_STRINGS } zk_wire_kind;
typedef struct {
    unsigned char kind, count; /* zk_wire_kind; the count's index (COUNT, ARRAY, STRINGS) */
    uint32_t bytes;
} zk_wire_step;
#include "lcm_wire_layout.h"

#define ZK__WREQ(x) ZK_WIRE_zednik_optimize_request_t_##x
#define ZK__WRSP(x) ZK_WIRE_zednik_optimize_response_t_##x

/* Largest request a client can encode that zkd decodes (SPEC 6.5, 7):
 * every array at its maximum, a reply_channel of LCM's 63 characters and
 * one-character configuration strings ("U", "D" or "-"), so 21388 bytes.
 * The precheck refuses anything longer as undecodable, and zkd's receive
 * thread drops it before it is kept. The fixed part (the fingerprint, the
 * fields of fixed size, every length) and the bytes per pose, group,
 * configuration and obstacle come from the schema; a new count, string
 * or string array needs its maximum here (lcm_wire.c's static asserts
 * stop the build until it has one; a fixed-size field or a numeric array
 * on an existing count needs nothing). */
#define ZK_LCM_CHANNEL_MAX 63 /* LCM_MAX_CHANNEL_NAME_LENGTH */
#define ZK_LCM_REQUEST_MAX (ZK__WREQ(FIXED) + (ZK_LCM_CHANNEL_MAX + 1) + \
                            ZK_MAX_POSES * ZK__WREQ(PER_n_poses) + ZK_MAX_GROUPS * ZK__WREQ(PER_n_groups) + \
                            ZK_MAX_POSES * ZK__WREQ(STRS_n_config) * (4 + 2) + \
                            ZK_MAX_OBSTACLES * ZK__WREQ(PER_n_obstacles))

/* Largest encoded response: every array at its maximum; status_name and
 * status_message ZK_MSG_MAX + 16 bytes each, the clearance link's name 16
 * (with their NULs; the lengths are in the fixed part). A new count or
 * string needs its maximum here too (asserted in lcm_wire.c). */
#define ZK_LCM_RESPONSE_MAX (ZK__WRSP(FIXED) + 2 * (ZK_MSG_MAX + 16) + 16 + \
                             ZK_MAX_GROUPS * ZK__WRSP(PER_n_groups) + ZK_MAX_PATH * ZK__WRSP(PER_n_path))

/* The request type's fingerprint before time_model and accel_factor
 * (SPEC 13): such a packet is refused naming it. */
#define ZK_LCM_REQUEST_FP_BEFORE_TIME_MODEL 0x7c9f35ed944a3990ull

/* Checks an encoded request before it is decoded: the fingerprint, the
 * counts against the maxima (the generated decoder would allocate what
 * they say), and the whole layout (the generated decoder leaks on a packet
 * that ends early; every string must end in its NUL; a packet longer than
 * ZK_LCM_REQUEST_MAX is not a request). Returns 0 (*id is
 * the request_id and decoding cannot fail), -1 with msg (undecodable), or
 * 1: well formed but not to be decoded (n_groups = 0, on which the
 * generated decoder has undefined behaviour, or n_obstacles beyond 64);
 * *id is set and msg is the error answer (status ZK_ESIZE), naming the
 * field. */
int zk_lcm_request_precheck(const void *buf, size_t len, int64_t *id, char *msg, size_t cap);

/* The reply_channel inside an encoded request that passed the precheck
 * (return value 0 or 1): a NUL-terminated string in buf. */
const char *zk_lcm_request_reply_channel(const void *buf);

/* 0 when buf is a whole zednik.optimize_response_t that the generated
 * decoder decodes completely (counts within the maxima, every string
 * whole and NUL-terminated), else -1: the client side's layout check,
 * as zk_lcm_request_precheck is zkd's. */
int zk_lcm_response_precheck(const void *buf, size_t len);

/* Decodes a heartbeat (zednik.status_t) from the network: the layout is
 * walked first (fingerprint, the numbers, three whole NUL-terminated
 * strings), so the generated decoder never leaks on a packet that ends
 * early nor hands back a string without its NUL. 0: *out holds it (free
 * with zednik_status_t_decode_cleanup); -1: not a heartbeat, nothing
 * allocated. */
int zk_lcm_status_decode(const void *buf, size_t len, zednik_status_t *out);

#endif

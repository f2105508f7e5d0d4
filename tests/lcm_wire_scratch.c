/* tests/lcm_wire_scratch.c - built and run by tests/check_lcm_wire.sh only,
 * against a scratch copy of lcmtypes/ whose request has two more fields
 * (int32_t scratch_extra after request_id, which moves every offset, and
 * int16_t scratch_marks[n_groups] after clearance_margin): the precheck,
 * compiled against that schema's generated layout, passes a whole
 * scratch message encoded by lcm-gen's encoder and refuses it cut at every
 * length. Exit 0 when all holds; each failure is a line on stderr. */
#include <stdio.h>
#include <string.h>

#include "lcm/lcm_wire.h"

static int fails;
#define CHECK(cond, ...) \
    do { \
        if (!(cond)) { fprintf(stderr, __VA_ARGS__); fputc('\n', stderr); fails++; } \
    } while (0)

static unsigned char buf[ZK_LCM_REQUEST_MAX];

static int encode(zednik_optimize_request_t *m)
{
    int n = zednik_optimize_request_t_encode(buf, 0, (int)sizeof buf, m);
    CHECK(n > 0 && n == zednik_optimize_request_t_encoded_size(m), "encode: %d bytes", n);
    return n;
}

int main(void)
{
    zednik_pose_t poses[2] = {{{0.1, 0.2, 0.3}, {1, 0, 0, 0}}, {{1, 2, 3}, {0, 1, 0, 0}}};
    int32_t sizes[2] = {1, 1};
    int8_t lin[2] = {0, 1};
    int16_t marks[2] = {3, 4};
    char *cfg[2] = {"U", "D"};
    double box[10] = {1, 1, 1, 0.1, 0.1, 0.1, 1, 0, 0, 0}, *boxes[1] = {box};
    zednik_optimize_request_t m = {
        .request_id = 42, .scratch_extra = 7, .n_poses = 2, .n_groups = 2, .n_config = 2, .n_obstacles = 1,
        .reply_channel = "R", .poses = poses, .group_sizes = sizes, .lin_interpolation = lin,
        .configuration = cfg, .obstacles = boxes, .scratch_marks = marks, .accel_factor = 2};
    int n = encode(&m);
    char msg[200];
    int64_t id = 0;
    int rc = zk_lcm_request_precheck(buf, (size_t)n, &id, msg, sizeof msg);
    CHECK(rc == 0 && id == 42, "whole scratch message (%d bytes): precheck %d, id %lld (%s)", n, rc, (long long)id,
          rc ? msg : "");
    CHECK(strcmp(zk_lcm_request_reply_channel(buf), "R") == 0, "reply_channel: '%s'",
          zk_lcm_request_reply_channel(buf));
    zednik_optimize_request_t d;
    CHECK(zednik_optimize_request_t_decode(buf, 0, n, &d) == n && d.scratch_extra == 7 && d.scratch_marks[1] == 4,
          "lcm-gen's decoder does not read the scratch fields back");
    zednik_optimize_request_t_decode_cleanup(&d);
    for (int len = 0; len < n; len++) {
        rc = zk_lcm_request_precheck(buf, (size_t)len, &id, msg, sizeof msg);
        const char *want = len < ZK__WREQ(PREFIX) ? "is too short" : "truncated or malformed";
        CHECK(rc == -1 && strstr(msg, want), "cut to %d of %d bytes: precheck %d (%s)", len, n, rc, msg);
    }
    /* the answers without decoding still find their counts */
    m.n_obstacles = 65;
    double *many[65];
    for (int i = 0; i < 65; i++) many[i] = box;
    m.obstacles = many;
    n = encode(&m);
    rc = zk_lcm_request_precheck(buf, (size_t)n, &id, msg, sizeof msg);
    CHECK(rc == 1 && strstr(msg, "65 obstacles exceed"), "65 obstacles: precheck %d (%s)", rc, msg);
    printf("scratch request: %d bytes with 65 obstacles; prefix %d, fixed %d, largest %d\n", n, ZK__WREQ(PREFIX),
           ZK__WREQ(FIXED), ZK_LCM_REQUEST_MAX);
    return fails != 0;
}

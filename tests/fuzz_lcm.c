/* tests/fuzz_lcm.c - libFuzzer target for the daemon's receive path: the
 * layout check, the generated LCM decoder, the conversion to a request and
 * its validation and preparation. LeakSanitizer catches a decoder that
 * allocates and fails (the layout check must prevent that); UBSan the
 * generated decoder's memcpy(NULL, buf, 0) on empty arrays (the layout
 * check answers n_groups = 0 and n_obstacles > 64 before decoding). Seeds:
 * tests/fuzz_corpus_lcm (re-encoded whenever zednik.optimize_request_t
 * changes its fingerprint).
 * Run longer:
 *   make fuzz && build/fuzz/fuzz_lcm -max_total_time=3600 build/fuzz/corpus_lcm */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "lcm/lcm_conv.h"

static zk_model_t M;
static zk_request_t R;
static zk_workspace_t WS;
static zk_response_t A;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!zk_model_ready(&M)) zk_model_nominal(&M);
    char msg[160];
    int64_t id;
    /* seed the fuzzer with valid encodings: an input starting with 'V'
     * is turned into a valid message built from its bytes */
    unsigned char enc[1 << 16];
    if (size > 8 && data[0] == 'V') {
        zk_request_defaults(&R, &M);
        R.n_poses = 1 + data[1] % 6;
        R.n_groups = R.n_lin = 1 + data[2] % 3;
        for (int i = 0; i < R.n_poses; i++) {
            for (int k = 0; k < 3; k++) R.poses[i].p[k] = (data[(3 + i + k) % size] - 128) / 64.0;
            R.poses[i].q[0] = 1;
        }
        for (int g = 0; g < R.n_groups; g++) R.group_sizes[g] = 1;
        /* half of them give the start as joints (poses[0] then ignored) */
        R.has_seed = R.start_from_joints = data[1] >> 7;
        /* up to three obstacles (SPEC 10) near the poses */
        R.n_obstacles = data[3] % 4;
        for (int i = 0; i < R.n_obstacles; i++) {
            zk_obstacle_t *o = &R.obstacles[i];
            for (int k = 0; k < 3; k++) {
                o->c[k] = (data[(5 + i + k) % size] - 128) / 64.0;
                o->h[k] = 0.05 + data[(9 + i + k) % size] / 256.0;
            }
            o->q[0] = 1;
            o->q[1] = o->q[2] = o->q[3] = 0;
        }
        R.clearance_margin = (data[4] & 3) * 0.01;
        static char cfg[ZK_MAX_POSES][2];
        static char *cfgp[ZK_MAX_POSES];
        zednik_optimize_request_t m;
        zk_lcm_from_request(&R, 1, "", &m, cfg, cfgp);
        int n = zednik_optimize_request_t_encode(enc, 0, sizeof enc, &m);
        if (n < 0) abort();
        /* then mutate it with the rest of the input */
        for (size_t i = 3; i < size && i - 3 < (size_t)n; i++) enc[(i * 131) % (size_t)n] ^= data[i];
        data = enc;
        size = (size_t)n - (data[size % (size_t)n] & 1);
    }
    int pre = zk_lcm_request_precheck(data, size, &id, msg, sizeof msg);
    if (pre > 0) { /* answered without decoding: the reply channel is in the packet */
        if (strnlen(zk_lcm_request_reply_channel(data), size) >= size) abort();
        return 0;
    }
    if (pre < 0) return 0;
    zednik_optimize_request_t m;
    if (zednik_optimize_request_t_decode(data, 0, (int)size, &m) < 0) abort(); /* precheck lied */
    if (m.request_id != id) abort();
    if (zk_lcm_to_request(&m, &M, &R, msg, sizeof msg) == ZK_OK) {
        R.max_feval = 1;
        R.exact_intervals = 0;
        zk_optimize_prepare(&M, &R, &WS, &A);
    }
    zednik_optimize_request_t_decode_cleanup(&m);
    return 0;
}

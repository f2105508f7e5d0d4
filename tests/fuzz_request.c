/* tests/fuzz_request.c - libFuzzer target: JSON decoding, validation and
 * the preparation of a request (path plan, intervals), then one loss
 * evaluation at the box centre. Built with ASan and UBSan (make fuzz);
 * `make test` runs it for a bounded time; run longer by hand:
 *   make fuzz && build/fuzz/fuzz_request -max_total_time=3600 \
 *       -max_len=8192 build/fuzz/corpus tests/fuzz_corpus */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "common/json_io.h"

static zk_model_t M;
static zk_request_t R;
static zk_workspace_t WS;
static zk_response_t A;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!zk_model_ready(&M)) zk_model_nominal(&M);
    char msg[256];
    if (zk_json_read_request((const char *)data, size, &M, &R, msg, sizeof msg) != ZK_OK) {
        if (!memchr(msg, '\0', sizeof msg)) abort(); /* messages stay terminated */
        return 0;
    }
    R.max_feval = 1; /* keep each input cheap */
    if (zk_optimize_prepare(&M, &R, &WS, &A) != ZK_OK) {
        if (A.status >= 0 || !A.message[0]) abort(); /* an error always says why */
        return 0;
    }
    double t[ZK_MAX_GROUPS], crit[ZK_NCRIT];
    for (int g = 0; g < R.n_groups; g++) {
        t[g] = 0.5 * (WS.box[g].lo + WS.box[g].hi);
        if (!(WS.box[g].lo <= WS.box[g].hi)) abort();
    }
    double f = zk_loss_at(&WS, t, crit, NULL);
    if (f != f) abort(); /* never NaN */
    return 0;
}

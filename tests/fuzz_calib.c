/* tests/fuzz_calib.c - libFuzzer target: the calibration inputs. The first
 * byte picks the parser: even = the measurement CSV (then the joint range
 * check and the filter on what parsed), odd = the setup JSON (calibration
 * keys and the cell with its pose sets). Built with ASan and UBSan (make fuzz); run longer by hand:
 *   make fuzz && build/fuzz/fuzz_calib -max_total_time=3600 -max_len=8192 \
 *       build/fuzz/corpus_calib tests/fuzz_corpus_calib */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "calib/calib.h"
#include "calib/poses_gen.h"

static zk_cell_t CELL;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1) return 0;
    const char *text = (const char *)data + 1;
    size_t len = size - 1;
    char msg[256];
    msg[0] = '\0';
    if (data[0] % 2 == 0) {
        zk_meas_list_t l;
        if (zk_meas_parse(text, len, &l, msg, sizeof msg)) {
            if (!msg[0] || !memchr(msg, '\0', sizeof msg) || l.m) abort(); /* says why, frees */
            return 0;
        }
        /* the joint range check names the line of what it refuses */
        static zk_model_t nominal;
        if (!zk_model_ready(&nominal)) zk_model_nominal(&nominal);
        msg[0] = '\0';
        if (zk_meas_check_joints(&nominal, &l, msg, sizeof msg) && !strstr(msg, "line "))
            abort();
        int *keep = malloc(sizeof(int) * (size_t)(l.n + 1));
        zk_cal_filter_t f;
        if (!keep || zk_cal_filter(&l, 3e-4, keep, &f)) abort(); /* out of memory */
        if (f.kept + f.missing + f.distance != l.n) abort();
        free(keep);
        zk_meas_free(&l);
        return 0;
    }
    zk_cal_setup_t s;
    if (zk_cal_setup_parse(text, len, &s, msg, sizeof msg) == 0) {
        if (!(s.threshold > 0) || !(s.rank_tol > 0)) abort();
    } else if (!msg[0]) abort();
    if (zk_cell_parse(text, len, &CELL, msg, sizeof msg) != 0 && !msg[0]) abort();
    return 0;
}

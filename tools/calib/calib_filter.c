/* tools/calib/calib_filter.c - SPEC 9 filtering: poses with a missing reflector,
 * and poses whose inter-reflector distances leave their medians (a swapped
 * or disturbed reflector) by more than the threshold. */
#include "calib/calib.h"
#include "common/stats.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const int zk__pair[3][2] = {{0, 1}, {0, 2}, {1, 2}};

int zk_cal_filter(const zk_meas_list_t *l, double threshold, int *keep, zk_cal_filter_t *out)
{
    memset(out, 0, sizeof *out);
    const unsigned all = (1u << ZK_CAL_NREFL) - 1;
    double *d = malloc(sizeof(double) * (size_t)(l->n ? l->n : 1));
    if (!d) return -1;
    for (int p = 0; p < 3; p++) {
        int n = 0;
        for (int i = 0; i < l->n; i++)
            if (l->m[i].have == all)
                d[n++] = zk_vec3_dist(l->m[i].r[zk__pair[p][0]], l->m[i].r[zk__pair[p][1]]);
        if (!n) continue;
        out->median[p] = zk_percentile(d, (size_t)n, 50);
    }
    free(d);
    for (int i = 0; i < l->n; i++) {
        const zk_meas_t *m = &l->m[i];
        keep[i] = 0;
        if (m->have != all) {
            out->missing++;
            continue;
        }
        int bad = 0;
        for (int p = 0; p < 3; p++)
            if (fabs(zk_vec3_dist(m->r[zk__pair[p][0]], m->r[zk__pair[p][1]]) - out->median[p]) >
                threshold)
                bad = 1;
        if (bad) out->distance++;
        else {
            keep[i] = 1;
            out->kept++;
        }
    }
    return 0;
}
